"""
Reading recorded logs back: decoded messages, and recovery of a truncated file.

A file whose writer was killed has no summary or index. The seeking reader refuses it,
but every complete chunk is still there: :func:`recover_messages` streams the records
with mcap's non-seeking reader in file order (``log_time_order=False``) and stops at the
first incomplete record.
"""

__all__ = ['read_messages', 'recover_messages', 'is_complete']


def read_messages(path, topics=None):
    """Yield ``(topic, log_time_ns, publish_time_ns, ros_msg)`` of a complete MCAP file."""
    from mcap_ros2.reader import read_ros2_messages

    for m in read_ros2_messages(path, topics=topics):
        yield m.channel.topic, m.log_time_ns, m.publish_time_ns, m.ros_msg


def is_complete(path):
    """Return whether the file ends with a summary (it was finished cleanly)."""
    from mcap.reader import make_reader

    with open(path, 'rb') as fh:
        try:
            return make_reader(fh).get_summary() is not None
        except Exception:  # a truncated file raises from the footer search
            return False


def recover_messages(path, topics=None):
    """
    Yield ``(topic, log_time_ns, publish_time_ns, ros_msg)`` from every complete chunk.

    Works on complete files too (in file order). Decoding uses the schemas stored in the
    file, so no ROS install is needed.
    """
    from mcap.exceptions import McapError
    from mcap.reader import NonSeekingReader
    from mcap_ros2.decoder import DecoderFactory

    with open(path, 'rb') as fh:
        reader = NonSeekingReader(fh, decoder_factories=[DecoderFactory()])
        it = reader.iter_decoded_messages(topics=topics, log_time_order=False)
        while True:
            try:
                schema, channel, message, ros_msg = next(it)
            except StopIteration:
                return
            except (McapError, EOFError, ValueError, OSError):
                return  # the truncated tail: everything before it was yielded
            yield channel.topic, message.log_time, message.publish_time, ros_msg
