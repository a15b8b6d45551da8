#pragma once
// Every group, dataset and attribute name of a checkpoint file (checkpoint.hpp), in one place;
// the run file's are in run_schema.hpp.
namespace rods::checkpoint_schema {

inline constexpr const char* kRoot = "/";
// Root attributes.
inline constexpr const char* kFormat = "format";  // kFormatName: tells a checkpoint from a run file
inline constexpr const char* kFormatName = "rods-checkpoint";
inline constexpr const char* kFormatVersion = "format_version";
inline constexpr const char* kRodsVersion = "rods_version";
inline constexpr const char* kRunId = "run_id";
inline constexpr const char* kStep = "step";
inline constexpr const char* kTime = "time";
inline constexpr const char* kParticles = "particles";  // particle count, walls included
inline constexpr const char* kContacts = "contacts";    // feature contact count
inline constexpr const char* kSceneToml = "scene_toml";
inline constexpr const char* kStateHash = "state_hash";
inline constexpr const char* kChecksum = "checksum";  // of every dataset's bytes and the scene

// Datasets, in the order they are written and hashed.
inline constexpr const char* kObjectGraph = "/object_graph";  // cereal: parameters, shapes, progress
inline constexpr const char* kParticleId = "/particles/id";
inline constexpr const char* kParticleShape = "/particles/shape";
inline constexpr const char* kParticleInvMass = "/particles/inv_mass";
inline constexpr const char* kParticleInvInertia = "/particles/inv_inertia";
inline constexpr const char* kParticleMass = "/particles/mass";
inline constexpr const char* kParticleX = "/particles/x";          // Gear columns
inline constexpr const char* kParticleY = "/particles/y";
inline constexpr const char* kParticleTheta = "/particles/theta";
inline constexpr const char* kParticleContactCount = "/particles/contact_count";
inline constexpr const char* kParticleIndexOfId = "/particles/index_of_id";
inline constexpr const char* kContactKey = "/contacts/key";
inline constexpr const char* kContactA = "/contacts/a";
inline constexpr const char* kContactB = "/contacts/b";
inline constexpr const char* kContactValues = "/contacts/values";  // 11 per contact

}  // namespace rods::checkpoint_schema
