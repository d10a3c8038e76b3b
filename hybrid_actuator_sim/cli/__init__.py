"""Command-line tools: each is ``build_parser()`` plus ``main(argv=None) -> int``."""
