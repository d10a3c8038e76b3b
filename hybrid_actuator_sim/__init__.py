"""
Real-time simulator of a hybrid electro-hydraulic actuator (smart-material pump + reeds).

``hybrid_actuator_sim.model`` is the physics (MODEL.md), ``integrators`` the time steppers,
``analysis`` the sweep and load-line tools, ``cli`` the command-line entry points and
``nodes`` the ROS 2 wrappers (the only part that imports rclpy).
"""

__version__ = '0.1.0'
