#pragma once
// Every group, dataset and attribute name of the run file (docs/output.md), in one place. The
// figure scripts read the same names from apps/figures/run_schema.py; tests/check_run_schema.py
// checks that the two agree (kFooBar here is FOO_BAR there), so a name changes in both or the
// test fails (it reads every string constant below).
#include <string>

namespace rods::run_schema {

// The root group and its attributes.
inline constexpr const char* kRoot = "/";
inline constexpr const char* kProgram = "program";
inline constexpr const char* kVersion = "version";
inline constexpr const char* kCreated = "created";
inline constexpr const char* kRunId = "run_id";
inline constexpr const char* kSceneToml = "scene_toml";  // the effective scene as TOML
inline constexpr const char* kUnstable = "unstable";     // a guard's diagnostic, when one stopped the run

// /scene: one attribute per scene key, named as the key ("particles.aspect_ratio").
inline constexpr const char* kScene = "/scene";

// A particle state: /snapshots/NNNNNN and /final. Datasets and attributes relative to its group.
inline constexpr const char* kSnapshots = "/snapshots";
inline constexpr const char* kPosition = "position";
inline constexpr const char* kVelocity = "velocity";
inline constexpr const char* kTheta = "theta";
inline constexpr const char* kOmega = "omega";
inline constexpr const char* kAspectRatio = "aspect_ratio";
inline constexpr const char* kId = "id";
inline constexpr const char* kTime = "time";
inline constexpr const char* kStep = "step";
inline constexpr const char* kCount = "count";
// Its cores for viewers (io/core_geometry.hpp), below the state's group; also /final/walls/core.
inline constexpr const char* kCore = "core";
inline constexpr const char* kCorePoints = "points";
inline constexpr const char* kCoreRadius = "radius";
inline constexpr const char* kCoreCells = "cells";
inline constexpr const char* kCoreOrientation = "orientation";

// /series: one extendible column per quantity; the last two with output.in_situ only.
inline constexpr const char* kSeries = "/series";
inline constexpr const char* kSeriesTime = "time";
inline constexpr const char* kSeriesInserted = "inserted";
inline constexpr const char* kSeriesKineticEnergy = "kinetic_energy";
inline constexpr const char* kSeriesContacts = "contacts";
inline constexpr const char* kSeriesMaxOverlap = "max_overlap";
inline constexpr const char* kSeriesStepsPerSecond = "steps_per_second";
inline constexpr const char* kSeriesCoordination = "coordination";
inline constexpr const char* kSeriesKineticRotational = "kinetic_rotational";

// /final: the last state (as a snapshot) and its attributes.
inline constexpr const char* kFinal = "/final";
inline constexpr const char* kStopReason = "stop_reason";
inline constexpr const char* kWallSeconds = "wall_seconds";
inline constexpr const char* kStateHash = "state_hash";
inline constexpr const char* kSettled = "settled";
inline constexpr const char* kRodsInFlight = "rods_in_flight";
inline constexpr const char* kKeDecades = "ke_decades";
inline constexpr const char* kKeOrders = "ke_orders";
inline constexpr const char* kFeedRateRequested = "feed_rate_requested";
inline constexpr const char* kFeedRateAchieved = "feed_rate_achieved";

// /final/contacts: one row per feature contact, and the network as lines.
inline constexpr const char* kFinalContacts = "/final/contacts";
inline constexpr const char* kContactKey = "key";
inline constexpr const char* kContactA = "a";
inline constexpr const char* kContactB = "b";
inline constexpr const char* kContactNormal = "normal";
inline constexpr const char* kContactPoint = "point";
inline constexpr const char* kContactOverlap = "overlap";
inline constexpr const char* kContactForce = "force";
inline constexpr const char* kNetworkPoints = "network_points";
inline constexpr const char* kNetworkCells = "network_cells";
inline constexpr const char* kNetworkNormalForce = "normal_force";
inline constexpr const char* kNetworkTangentialForce = "tangential_force";
inline constexpr const char* kNetworkCohesive = "cohesive";

// /final/walls: endpoints (m x 4), radius (m) and their cores.
inline constexpr const char* kFinalWalls = "/final/walls";
inline constexpr const char* kWallEndpoints = "endpoints";
inline constexpr const char* kWallRadius = "radius";

// /analysis (rods analyze): attributes, and datasets relative to the group.
inline constexpr const char* kAnalysis = "/analysis";
inline constexpr const char* kAnalysisAspectRatio = "aspect_ratio";
inline constexpr const char* kAnalysisBondNumber = "bond_number";
inline constexpr const char* kAnalysisFriction = "friction";
inline constexpr const char* kAnalysisRods = "rods";
inline constexpr const char* kAnalysisSeed = "seed";
inline constexpr const char* kAnalysisYMax = "y_max";
inline constexpr const char* kAnalysisBoxWidth = "box_width";
inline constexpr const char* kAnalysisBulkFraction = "bulk_fraction";
inline constexpr const char* kAnalysisBulkX0 = "bulk_x0";
inline constexpr const char* kAnalysisBulkY0 = "bulk_y0";
inline constexpr const char* kAnalysisBulkX1 = "bulk_x1";
inline constexpr const char* kAnalysisBulkY1 = "bulk_y1";
inline constexpr const char* kAnalysisStressUnit = "stress_unit";
inline constexpr const char* kAnalysisAverageSeconds = "average_seconds";
inline constexpr const char* kAnalysisAverageSteps = "average_steps";
inline constexpr const char* kAnalysisAverageWindows = "average_windows";
inline constexpr const char* kAnalysisAverageTotalSeconds = "average_total_seconds";
inline constexpr const char* kAnalysisAverageDisplacementMedian = "average_displacement_median";
inline constexpr const char* kAnalysisAverageKeStart = "average_ke_start";
inline constexpr const char* kAnalysisAverageKeEnd = "average_ke_end";
inline constexpr const char* kAnalysisForceResidualMedian = "force_residual_median";
inline constexpr const char* kAnalysisForceResidualInstantaneousMedian = "force_residual_instantaneous_median";
inline constexpr const char* kAnalysisForceResidualP90 = "force_residual_p90";
// The two Janssen fits: prefix + suffix ("janssen_sigma_m", "janssen_load_converged").
inline constexpr const char* kJanssenPrefix = "janssen_";
inline constexpr const char* kJanssenLoadPrefix = "janssen_load_";
inline constexpr const char* kFitSigmaM = "sigma_m";
inline constexpr const char* kFitSigmaMError = "sigma_m_error";
inline constexpr const char* kFitHS = "h_s";
inline constexpr const char* kFitHSError = "h_s_error";
inline constexpr const char* kFitConverged = "converged";
inline constexpr const char* kFitPoints = "points";
inline constexpr const char* kDensityHeight = "density/height";
inline constexpr const char* kDensityFraction = "density/fraction";
inline constexpr const char* kOrientationTheta = "orientation/theta";
inline constexpr const char* kOrientationDensity = "orientation/density";
inline constexpr const char* kCorrelationR = "correlation/r";
inline constexpr const char* kCorrelationQ = "correlation/q";
inline constexpr const char* kCorrelationPairs = "correlation/pairs";
inline constexpr const char* kPrincipalPhi = "principal/phi";
inline constexpr const char* kPrincipalDensity = "principal/density";
inline constexpr const char* kPressureDepth = "pressure/depth";
inline constexpr const char* kPressurePressure = "pressure/pressure";
inline constexpr const char* kPressureRods = "pressure/rods";
inline constexpr const char* kPressureField = "pressure/field";
inline constexpr const char* kLoadDepth = "load/depth";
inline constexpr const char* kLoadVerticalStress = "load/vertical_stress";
inline constexpr const char* kLoadWeight = "load/weight";
inline constexpr const char* kLoadWallSupport = "load/wall_support";
inline constexpr const char* kLoadRodsAbove = "load/rods_above";
inline constexpr const char* kWallDepth = "wall/depth";
inline constexpr const char* kWallNormalStress = "wall/normal_stress";
inline constexpr const char* kWallShearStress = "wall/shear_stress";
inline constexpr const char* kParticleStressSigma = "particle_stress/sigma";
inline constexpr const char* kParticleStressMajor = "particle_stress/major";
inline constexpr const char* kParticleStressMinor = "particle_stress/minor";
inline constexpr const char* kParticleStressPhi = "particle_stress/phi";

// /averaged_packing (rods analyze --average): the time-averaged packing, tied to /final by
// state_hash; attributes as AveragingReport's fields, datasets relative to the group.
inline constexpr const char* kAveragedPacking = "/averaged_packing";
inline constexpr const char* kAverageSeconds = "seconds";
inline constexpr const char* kAverageTotalSeconds = "total_seconds";
inline constexpr const char* kAverageKeStart = "ke_start";
inline constexpr const char* kAverageKeEnd = "ke_end";
inline constexpr const char* kAverageResidualMedian = "residual_median";
inline constexpr const char* kAverageResidualP90 = "residual_p90";
inline constexpr const char* kAverageResidualStartMedian = "residual_start_median";
inline constexpr const char* kAverageDisplacementMedian = "displacement_median";
inline constexpr const char* kAverageSteps = "steps";
inline constexpr const char* kAverageWindows = "windows";
inline constexpr const char* kAveragedX = "x";
inline constexpr const char* kAveragedY = "y";
inline constexpr const char* kAveragedContactA = "contact_a";
inline constexpr const char* kAveragedContactB = "contact_b";
inline constexpr const char* kAveragedContactPoint = "contact_point";
inline constexpr const char* kAveragedContactForce = "contact_force";

}  // namespace rods::run_schema

namespace rods {

// "group/name" (no doubled slash after the root).
inline std::string schemaPath(const std::string& group, const std::string& name) {
  return group == "/" ? "/" + name : group + "/" + name;
}

}  // namespace rods
