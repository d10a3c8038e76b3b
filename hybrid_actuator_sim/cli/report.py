"""
``hybrid-actuator-report``: summary, CSV and plots of a recorded MCAP log.

The work is in :mod:`hybrid_actuator_sim.logs.report`; this parses the arguments.
"""

import argparse
import json
import os
import sys

from ..logs.report import export_csv, format_summary, load_log, plot_log, summarize

__all__ = ['build_parser', 'main']

_EXAMPLES = """examples:
  hybrid-actuator-report actuator_20261213_080000.mcap
  hybrid-actuator-report run.mcap --csv out --topics joint_states,pressure/manifold
  hybrid-actuator-report run.mcap --plots plots --json
  hybrid-actuator-report run.mcap run_0001.mcap run_0002.mcap   # a split series
"""


def build_parser():
    """Return the argument parser of ``hybrid-actuator-report``."""
    p = argparse.ArgumentParser(prog='hybrid-actuator-report', description='Summarize a '
                                'recorded actuator run; export CSV and PNG plots. A file '
                                'truncated by a killed recorder is read up to its last '
                                'complete chunk.',
                                formatter_class=argparse.RawDescriptionHelpFormatter,
                                epilog=_EXAMPLES)
    p.add_argument('logs', metavar='LOG.mcap', nargs='+',
                   help='the recorded MCAP file, or all files of a split series')
    p.add_argument('--csv', metavar='DIR', help='write one CSV per topic into DIR')
    p.add_argument('--topics', metavar='A,B', help='topics for --csv (default: all)')
    p.add_argument('--plots', metavar='DIR', help='write PNG plots into DIR')
    p.add_argument('--json', action='store_true', help='print the summary as JSON')
    return p


def main(argv=None):
    """Run the report CLI; return the exit code (0 ok, 2 bad input)."""
    parser = build_parser()
    args = parser.parse_args(argv)
    for path in args.logs:
        if not os.path.isfile(path):
            parser.error(f'LOG.mcap {path!r}: no such file')
    try:
        log = load_log(args.logs)
    except Exception as exc:  # mcap raises several types for a file that is not MCAP
        parser.error(f'LOG.mcap {" ".join(args.logs)!r}: not a readable MCAP file ({exc})')
    summary = summarize(log)
    print(json.dumps(summary, indent=1) if args.json else format_summary(summary))
    if args.csv:
        topics = args.topics.split(',') if args.topics else None
        try:
            paths = export_csv(log, args.csv, topics)
        except ValueError as exc:
            parser.error(f'--topics: {exc}')
        print(f'CSV: {", ".join(paths)}', file=sys.stderr)
    if args.plots:
        print(f'plots: {", ".join(plot_log(log, args.plots))}', file=sys.stderr)
    return 0


if __name__ == '__main__':  # pragma: no cover
    sys.exit(main())
