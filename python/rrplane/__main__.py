"""``python -m rrplane``: the command line."""

import sys

try:
    from .cli import main
except KeyboardInterrupt:  # Ctrl-C while the package loads: one line, like everywhere else
    print("rrplane: interrupted", file=sys.stderr)
    raise SystemExit(130) from None

raise SystemExit(main())
