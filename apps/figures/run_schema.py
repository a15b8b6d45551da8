"""Every group, dataset and attribute name of the run file (docs/output.md), for the figure scripts.

The same names as io/run_schema.hpp (kFooBar there is FOO_BAR here); tests/check_run_schema.py checks
that the two agree. Paths are absolute ("/final"); names inside a group are relative ("density/height").
"""

# The root group and its attributes.
ROOT = "/"
PROGRAM = "program"
VERSION = "version"
CREATED = "created"
RUN_ID = "run_id"
SCENE_TOML = "scene_toml"  # the effective scene as TOML
UNSTABLE = "unstable"  # a guard's diagnostic, when one stopped the run

# /scene: one attribute per scene key, named as the key ("particles.aspect_ratio").
SCENE = "/scene"

# A particle state: /snapshots/NNNNNN and /final. Datasets and attributes relative to its group.
SNAPSHOTS = "/snapshots"
POSITION = "position"
VELOCITY = "velocity"
THETA = "theta"
OMEGA = "omega"
ASPECT_RATIO = "aspect_ratio"
ID = "id"
TIME = "time"
STEP = "step"
COUNT = "count"
# Its cores for viewers (io/core_geometry.hpp), below the state's group; also /final/walls/core.
CORE = "core"
CORE_POINTS = "points"
CORE_RADIUS = "radius"
CORE_CELLS = "cells"
CORE_ORIENTATION = "orientation"

# /series: one extendible column per quantity; the last two with output.in_situ only.
SERIES = "/series"
SERIES_TIME = "time"
SERIES_INSERTED = "inserted"
SERIES_KINETIC_ENERGY = "kinetic_energy"
SERIES_CONTACTS = "contacts"
SERIES_MAX_OVERLAP = "max_overlap"
SERIES_STEPS_PER_SECOND = "steps_per_second"
SERIES_COORDINATION = "coordination"
SERIES_KINETIC_ROTATIONAL = "kinetic_rotational"

# /final: the last state (as a snapshot) and its attributes.
FINAL = "/final"
STOP_REASON = "stop_reason"
WALL_SECONDS = "wall_seconds"
STATE_HASH = "state_hash"
SETTLED = "settled"
RODS_IN_FLIGHT = "rods_in_flight"
KE_DECADES = "ke_decades"
KE_ORDERS = "ke_orders"
FEED_RATE_REQUESTED = "feed_rate_requested"
FEED_RATE_ACHIEVED = "feed_rate_achieved"

# /final/contacts: one row per feature contact, and the network as lines.
FINAL_CONTACTS = "/final/contacts"
CONTACT_KEY = "key"
CONTACT_A = "a"
CONTACT_B = "b"
CONTACT_NORMAL = "normal"
CONTACT_POINT = "point"
CONTACT_OVERLAP = "overlap"
CONTACT_FORCE = "force"
NETWORK_POINTS = "network_points"
NETWORK_CELLS = "network_cells"
NETWORK_NORMAL_FORCE = "normal_force"
NETWORK_TANGENTIAL_FORCE = "tangential_force"
NETWORK_COHESIVE = "cohesive"

# /final/walls: endpoints (m x 4), radius (m) and their cores.
FINAL_WALLS = "/final/walls"
WALL_ENDPOINTS = "endpoints"
WALL_RADIUS = "radius"

# /analysis (rods analyze): attributes, and datasets relative to the group.
ANALYSIS = "/analysis"
ANALYSIS_ASPECT_RATIO = "aspect_ratio"
ANALYSIS_BOND_NUMBER = "bond_number"
ANALYSIS_FRICTION = "friction"
ANALYSIS_RODS = "rods"
ANALYSIS_SEED = "seed"
ANALYSIS_Y_MAX = "y_max"
ANALYSIS_BOX_WIDTH = "box_width"
ANALYSIS_BULK_FRACTION = "bulk_fraction"
ANALYSIS_BULK_X0 = "bulk_x0"
ANALYSIS_BULK_Y0 = "bulk_y0"
ANALYSIS_BULK_X1 = "bulk_x1"
ANALYSIS_BULK_Y1 = "bulk_y1"
ANALYSIS_STRESS_UNIT = "stress_unit"
ANALYSIS_AVERAGE_SECONDS = "average_seconds"
ANALYSIS_AVERAGE_STEPS = "average_steps"
ANALYSIS_AVERAGE_WINDOWS = "average_windows"
ANALYSIS_AVERAGE_TOTAL_SECONDS = "average_total_seconds"
ANALYSIS_AVERAGE_DISPLACEMENT_MEDIAN = "average_displacement_median"
ANALYSIS_AVERAGE_KE_START = "average_ke_start"
ANALYSIS_AVERAGE_KE_END = "average_ke_end"
ANALYSIS_FORCE_RESIDUAL_MEDIAN = "force_residual_median"
ANALYSIS_FORCE_RESIDUAL_INSTANTANEOUS_MEDIAN = "force_residual_instantaneous_median"
ANALYSIS_FORCE_RESIDUAL_P90 = "force_residual_p90"
# The two Janssen fits: prefix + suffix ("janssen_sigma_m", "janssen_load_converged").
JANSSEN_PREFIX = "janssen_"
JANSSEN_LOAD_PREFIX = "janssen_load_"
FIT_SIGMA_M = "sigma_m"
FIT_SIGMA_M_ERROR = "sigma_m_error"
FIT_HS = "h_s"
FIT_HS_ERROR = "h_s_error"
FIT_CONVERGED = "converged"
FIT_POINTS = "points"
DENSITY_HEIGHT = "density/height"
DENSITY_FRACTION = "density/fraction"
ORIENTATION_THETA = "orientation/theta"
ORIENTATION_DENSITY = "orientation/density"
CORRELATION_R = "correlation/r"
CORRELATION_Q = "correlation/q"
CORRELATION_PAIRS = "correlation/pairs"
PRINCIPAL_PHI = "principal/phi"
PRINCIPAL_DENSITY = "principal/density"
PRESSURE_DEPTH = "pressure/depth"
PRESSURE_PRESSURE = "pressure/pressure"
PRESSURE_RODS = "pressure/rods"
PRESSURE_FIELD = "pressure/field"
LOAD_DEPTH = "load/depth"
LOAD_VERTICAL_STRESS = "load/vertical_stress"
LOAD_WEIGHT = "load/weight"
LOAD_WALL_SUPPORT = "load/wall_support"
LOAD_RODS_ABOVE = "load/rods_above"
WALL_DEPTH = "wall/depth"
WALL_NORMAL_STRESS = "wall/normal_stress"
WALL_SHEAR_STRESS = "wall/shear_stress"
PARTICLE_STRESS_SIGMA = "particle_stress/sigma"
PARTICLE_STRESS_MAJOR = "particle_stress/major"
PARTICLE_STRESS_MINOR = "particle_stress/minor"
PARTICLE_STRESS_PHI = "particle_stress/phi"

# /averaged_packing (rods analyze --average): the time-averaged packing, tied to /final by
# state_hash; attributes as AveragingReport's fields, datasets relative to the group.
AVERAGED_PACKING = "/averaged_packing"
AVERAGE_SECONDS = "seconds"
AVERAGE_TOTAL_SECONDS = "total_seconds"
AVERAGE_KE_START = "ke_start"
AVERAGE_KE_END = "ke_end"
AVERAGE_RESIDUAL_MEDIAN = "residual_median"
AVERAGE_RESIDUAL_P90 = "residual_p90"
AVERAGE_RESIDUAL_START_MEDIAN = "residual_start_median"
AVERAGE_DISPLACEMENT_MEDIAN = "displacement_median"
AVERAGE_STEPS = "steps"
AVERAGE_WINDOWS = "windows"
AVERAGED_X = "x"
AVERAGED_Y = "y"
AVERAGED_CONTACT_A = "contact_a"
AVERAGED_CONTACT_B = "contact_b"
AVERAGED_CONTACT_POINT = "contact_point"
AVERAGED_CONTACT_FORCE = "contact_force"

# "group/name" (no doubled slash after the root).


def path(group, name):
    """"group/name" (no doubled slash after the root)."""
    return "/" + name if group == "/" else group + "/" + name
