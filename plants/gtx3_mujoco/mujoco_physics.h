#pragma once
/// The GTX-III's physics in MuJoCo (2.2.2, Debian libmujoco-dev): gtx3::Physics
/// (plants/gtx3/physics.h) over MuJoCo's dynamics and contact, so that the robot software of
/// plants/gtx3 runs unchanged on a second engine (plant `gtx3_mujoco`, docs/plants.md §3).
///
/// The model is MuJoCo's own import of the same URDF, completed from the robot spec
/// (MujocoModelXml): a free joint on the torso, one motor per servo driven by the spec's servo
/// law (explicit, from the state at the start of each step), joint armature servo.armature_kgm2
/// (the joint_space armature), the URDF's collision spheres against a ground plane with solref,
/// solimp and friction mapped from multibody.contact (MujocoContactMapping), the IMU as a site
/// with gyro and accelerometer sensors, Euler integration at integrator.step_s.
#include <memory>
#include <string>

#include "plants/gtx3/gtx3_plant.h"
#include "plants/gtx3/physics.h"

namespace gaitproof::gtx3 {

/// The contact parameters MuJoCo gets for multibody.contact (docs/plants.md §3.2): the spec's
/// Hertz / Hunt-Crossley law linearised at one sole sphere's share of the robot's weight in
/// single support (four sole spheres), as MuJoCo's mass-spring-damper reference.
struct MujocoContactMapping {
  double sphere_load_N{0.0};        ///< the static load linearised about
  double static_depth_m{0.0};       ///< the spec law's penetration under that load
  double stiffness_N_per_m{0.0};    ///< its tangent stiffness there
  double damping_Ns_per_m{0.0};     ///< its Hunt-Crossley damping there
  double natural_frequency_radps{0.0};  ///< sqrt(stiffness / mass share)
  double damping_ratio{0.0};
  double timeconst_s{0.0};          ///< solref[0] = 1 / (ratio · frequency)
  double impedance{0.0};            ///< solimp d (constant over the penetration)
  double mujoco_static_depth_m{0.0};  ///< MuJoCo's static penetration with these (1 − d)·g·τ²·ζ²
  double friction{0.0};             ///< the Coulomb coefficient (static_friction)
};
MujocoContactMapping MapContact(const Gtx3RobotSpec& spec, double robot_mass_kg, double sole_sphere_radius_m);

/// The complete MJCF for `spec` from the URDF at `urdf_path` (MuJoCo's URDF importer plus the
/// additions above). Throws InputError when MuJoCo cannot load the URDF.
std::string MujocoModelXml(const Gtx3RobotSpec& spec, const Kinematics& kin, const std::string& urdf_path);

/// The physics for the plant (a Gtx3PhysicsFactory).
std::unique_ptr<Physics> MakeMujocoPhysics(const Kinematics& kin, const Gtx3RobotSpec& spec,
                                           const std::string& urdf_path);

/// The GTX-III plant on MuJoCo: MakeGtx3PlantOn with MakeMujocoPhysics, name "gtx3_mujoco".
std::unique_ptr<Plant> MakeGtx3MujocoPlant(const Gtx3RobotSpec& spec, const std::string& repo_root);

/// MuJoCo's version as it reports it (mj_version), e.g. "2.2.2".
std::string MujocoVersion();

}  // namespace gaitproof::gtx3
