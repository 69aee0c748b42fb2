"""The MBS-check kit: exact references for multibody codes and the judge of their results.

One public namespace over three single-concern modules:

- tables with units, read in bounded chunks (:func:`read_table`,
  :func:`write_table`, :class:`Table`; ``wheelset._tables``);
- exact reference trajectories (:func:`reference_trajectory`,
  :func:`theta_from_y`; ``wheelset._reference``);
- the comparison in four steps, :func:`prepare`, :func:`segment`,
  :func:`measure` and :func:`judge`, run together by :func:`compare`
  (``wheelset._compare``).
"""
from ._compare import (DEFAULT_TOLERANCES, ComparisonResult, Criterion, Cycles, Measurement,
                       Record, compare, growth_per_cycle, judge, measure, prepare, segment)
from ._reference import (MAX_SAMPLES, profile_reference_trajectory, reference_trajectory,
                         theta_from_y)
from ._tables import (COLUMNS, MAX_BYTES, SI_UNITS, Table, geometry_from_metadata, read_table,
                      write_table)

__all__ = ["compare", "prepare", "segment", "measure", "judge", "growth_per_cycle",
           "ComparisonResult", "Criterion", "Record", "Cycles", "Measurement", "Table",
           "read_table", "write_table", "reference_trajectory", "profile_reference_trajectory",
           "geometry_from_metadata",
           "theta_from_y", "DEFAULT_TOLERANCES", "MAX_BYTES", "MAX_SAMPLES", "COLUMNS",
           "SI_UNITS"]
