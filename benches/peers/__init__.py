"""Time rrplane against its peers and write benches/RESULTS.md.

Peers, each of the same equations (docs/theory.md §6.3, §10.1):

* inverse dynamics, station case, the cycloidal law evaluated per sample: a numpy closed form
  (chunked), a scalar C loop with libm sin/cos (``closed_form.c``, built here with the system C
  compiler and loaded with ctypes, timed inside C with clock_gettime), Pinocchio's RNEA called
  per sample from Python and its batched ``rneaInParallel``;
* forward dynamics: a numpy batched RK4 of a batch of trajectories (different masses), and
  SciPy's ``solve_ivp`` (DOP853) of one trajectory at the tolerance rrplane's dopri5 is given;
* the sweep: numpy computing the same reductions (peak |M|, rms, power peaks, work by
  trapezoid) chunk by chunk.

Every peer is first checked to agree numerically with rrplane (or, where rrplane lacks the
feature, with another peer). The implementations of one benchmark are then timed round-robin
(one run of each per round, so a change in the machine's load hits them alike) and the median
of each is reported.

The package, one module per part: ``cases`` (the cases' parameters, from first principles),
``numpy_peer``, ``c_peer`` (``benches/closed_form.c`` via ctypes), ``pinocchio_peer``,
``scipy_peer``, ``rrplane_side`` (the rrplane calls timed), ``harness`` (round-robin timing,
rows, agreement checks), ``benchmarks`` (the four benchmarks), ``report`` (the environment and
the one writer of RESULTS.md) and ``main`` (the command line). Every peer and the harness need
only numpy, SciPy, Pinocchio and a C compiler (``pip install ".[test]"`` installs the Python
ones).

Run from the repository root::

    python benches/peers.py            # target sizes (3-4 minutes), writes benches/RESULTS.md
    python benches/peers.py --quick    # smaller sizes, for a smoke test

OPENBLAS_CORETYPE / OPENBLAS_L2_SIZE, when set, slow a current numpy; the script re-executes
itself without them (``--keep-openblas-env`` to keep them) and records which it did.
"""
