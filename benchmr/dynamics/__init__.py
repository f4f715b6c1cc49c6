"""Forward-propagation models of wheeled robots: their equations, bounds and a compiled fixed-step integrator.

* :mod:`benchmr.dynamics.integrate`: the classical Runge-Kutta step (RK4) and fixed-step integration, compiled
  with numba, for any model's derivative.
* :mod:`benchmr.dynamics.models`: the kinematic car and the kinematic single-track model (Bench-MR's two
  forward propagations), as :class:`~benchmr.dynamics.models.Model` objects with a compiled kernel.
* :mod:`benchmr.dynamics.steer`: each model as an option of the ``steer`` group (``steer=kinematic_car``,
  ``steer=kinematic_single_track``).
"""

from benchmr.dynamics.models import KinematicCarModel, KinematicSingleTrackModel, Model, ModelKernel

__all__ = ["KinematicCarModel", "KinematicSingleTrackModel", "Model", "ModelKernel"]
