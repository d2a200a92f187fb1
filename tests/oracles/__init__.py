"""The independent references the tests compare rrplane against.

Every module here is a transcription written for the tests, from the paper, from
docs/theory.md or from first principles, and shares no code with rrplane's core computations
(``rrplane._core`` and the Python that calls it). Where a module builds an ``rrplane.Arm`` or
``rrplane.Platform`` it does so only to hand the same raw parameters to the code under test; no
oracle value is ever read back from rrplane.

* :mod:`oracles.constants`: the paper's arm and law, the station, tolerances, standard
  platforms, shared by the test files;
* :mod:`oracles.bars`: raw bar parameters and the coefficients A11 A12 A22 K1 K2;
* :mod:`oracles.motion`: the motion law (1)-(2) and the platform's rate law (spin-up);
* :mod:`oracles.closed_form`: the closed forms of docs/theory.md (inertial torques, platform
  frame forces, energies, the Jacobi integral), written once for numpy, SymPy and mpmath;
* :mod:`oracles.energy`: the inertial-frame kinetic energy and angular momentum from the bars'
  point velocities (first principles);
* :mod:`oracles.paper`: the paper's printed systems (6), (11), (20), (28), (33);
* :mod:`oracles.pinocchio_chain`: the Pinocchio chain (RNEA) of the arm on its platform;
* :mod:`oracles.pinocchio_loads`: the loads on the platform from that chain (the platform
  joint's torque, the hinge's transmitted force) and the gradient's force and moment by mpmath;
* :mod:`oracles.gradient`: the gravity gradient by mpmath quadrature and the tidal potential;
* :mod:`oracles.samples`: random joint states and the normwise error rules;
* :mod:`oracles.differences`: finite differences extrapolated (Richardson), central and
  one-sided;
* :mod:`oracles.reductions`: the sweep's eight reductions of a time series.

``tests`` is on ``sys.path`` (``pythonpath`` in pyproject's ``[tool.pytest.ini_options]``), so
a test file imports ``from oracles.bars import Bars``.
"""
