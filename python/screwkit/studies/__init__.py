"""Large studies: millions of IK solves or simulations, here or on a Dask cluster
(``pip install screwkit[studies]``).

- :func:`reachability`: the reachability (capability) map of an arm — for every voxel of its reach
  sphere, the fraction of evenly spread orientations it can take there, and the best manipulability
  (Zacharias et al. 2007; ROS's Reuleaux). Result: :class:`ReachabilityMap`.
- :func:`ik_dataset`: n random in-limit configurations, their poses and the solutions
  :meth:`screwkit.Robot.ik` finds. Result: :class:`IkDataset`.
- :func:`sweep`: any picklable function over a list of parameter sets, results in input order.

Without a client, the work runs on this machine (the native batches). With a
``dask.distributed.Client`` or a scheduler address, it is cut into tasks of about a second; robots
travel pickled and results come back in order. The same seed gives the same result bit for bit
whatever the client, chunk size or number of workers: every random draw is a function of (seed,
item index), never of a task's position. A worker that dies loses nothing: Dask reruns its tasks.
dask is imported only when a client is given.

>>> from screwkit import robots, studies
>>> m = studies.reachability(robots.load("ur5"), voxel=0.4, orientations=8)
>>> float(m.score.max()) <= 1.0, m.robot_name
(True, 'ur5')
"""

from screwkit.studies._common import StudyError
from screwkit.studies._ikdata import IkDataset, ik_dataset
from screwkit.studies._reach import ReachabilityMap, orientation_set, reach_sphere, reachability, yoshikawa
from screwkit.studies._sweep import sweep

__all__ = ["IkDataset", "ReachabilityMap", "StudyError", "ik_dataset", "orientation_set", "reach_sphere",
           "reachability", "sweep", "yoshikawa"]
