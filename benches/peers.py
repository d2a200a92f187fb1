"""Entry point of the peer comparison: ``python benches/peers.py [--quick]``.

The benchmarks live in the package ``benches/peers/`` (one module per peer, rrplane's side,
the timing harness and the report writer); see its docstring and benches/README.md.
"""

from __future__ import annotations

import sys

# benches/ is sys.path[0] when this file runs as a script; the package benches/peers/ takes
# precedence over this module's own name there.
from peers.main import main

if __name__ == "__main__":
    sys.exit(main())
