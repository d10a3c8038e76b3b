"""Opening a node's MCAP output: one clear line for a path that cannot be written."""

import os

from ..logs.writer import McapLogWriter
from ._spin import StartupError

__all__ = ['open_writer']


def open_writer(node, parameter, output, overwrite, **options):
    """
    Return an McapLogWriter on ``output`` (the value of the node's ``parameter``).

    ``options`` (compression, chunk size, splits) that the writer refuses are logged and
    replaced by its defaults; an unwritable path raises StartupError naming the parameter.
    An existing file is kept, unless ``overwrite``: the writer picks the next free name,
    and a warning says which.
    """
    try:
        try:
            writer = McapLogWriter(output, overwrite=overwrite, **options)
        except ValueError as exc:
            node.get_logger().error(f'{exc}; using zstd, 1 MiB chunks, no split')
            writer = McapLogWriter(output, overwrite=overwrite)
    except OSError as exc:
        raise StartupError(f'{parameter} {output}: cannot write it ({exc.strerror or exc}); '
                           'give a writable .mcap path') from None
    if os.path.abspath(writer.paths[0]) != os.path.abspath(output):
        node.get_logger().warning(f'{parameter} {output} exists: writing {writer.paths[0]} '
                                  'instead (overwrite:=true replaces it)')
    return writer
