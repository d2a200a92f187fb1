"""The former module of ``rrplane sweep``, kept so that old imports and
``python -m rrplane.sweep_cli CONFIG.toml --out STORE`` still work.

The TOML reader is :mod:`rrplane.sweep.config`; the command is :mod:`rrplane.cli.sweep`.
"""

import sys

from .cli.sweep import add_parser, main, run, summary
from .sweep.config import (
    DEFAULT_ARM,
    DEFAULT_COUNT,
    DEFAULT_MOTION,
    ConfigError,
    SweepConfig,
    load_config,
    parse_config,
)

__all__ = ["DEFAULT_ARM", "DEFAULT_COUNT", "DEFAULT_MOTION", "ConfigError", "SweepConfig",
           "add_parser", "load_config", "main", "parse_config", "run", "summary"]

if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
