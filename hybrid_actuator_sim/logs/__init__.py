"""
MCAP logs: ros2msg schemas, a splitting writer, readers (with recovery) and reports.

No rclpy here: the recorder node hands serialized CDR to :class:`McapLogWriter`.
"""
