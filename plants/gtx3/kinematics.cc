#include "plants/gtx3/kinematics.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace gaitproof::gtx3 {

Mat3 RotX(double a) { return Eigen::AngleAxisd(a, V3::UnitX()).toRotationMatrix(); }
Mat3 RotY(double a) { return Eigen::AngleAxisd(a, V3::UnitY()).toRotationMatrix(); }
Mat3 RotZ(double a) { return Eigen::AngleAxisd(a, V3::UnitZ()).toRotationMatrix(); }

namespace {
constexpr double kStructureTol = 1e-9;
}

Kinematics::Kinematics(const RobotModel& model, const MultibodyNames& names, double knee_min_rad)
    : model_(model), knee_min_rad_(knee_min_rad) {
  const std::array<V3, kJointsPerLeg> axes{V3::UnitZ(), V3::UnitX(), V3::UnitY(),
                                           V3::UnitY(), V3::UnitY(), V3::UnitX()};
  for (Side s : {Side::kRight, Side::kLeft}) {
    const std::vector<std::string>& jn = s == Side::kRight ? names.right_leg_joints : names.left_leg_joints;
    if (jn.size() != kJointsPerLeg) throw InputError("multibody.names: a leg needs 6 joints");
    std::array<const ModelLink*, kJointsPerLeg> L{};
    for (int k = 0; k < kJointsPerLeg; ++k) {
      const int j = model_.JointIndex(jn[static_cast<std::size_t>(k)]);
      servo_joints_[static_cast<std::size_t>(ServoIndex(s, k))] = j;
      L[static_cast<std::size_t>(k)] = &model_.links[static_cast<std::size_t>(model_.joints[static_cast<std::size_t>(j)].link)];
      const ModelLink& link = *L[static_cast<std::size_t>(k)];
      auto bad = [&](const std::string& what) {
        throw InputError("leg joint '" + jn[static_cast<std::size_t>(k)] + "': " + what);
      };
      if ((link.axis_L - axes[static_cast<std::size_t>(k)]).norm() > kStructureTol) bad("unexpected axis");
      if (!link.X_PJ.linear().isIdentity(kStructureTol)) bad("rotated joint frame");
      if (k > 0 && link.parent != model_.joints[static_cast<std::size_t>(
                                       model_.JointIndex(jn[static_cast<std::size_t>(k - 1)]))].link)
        bad("not a serial chain");
    }
    const V3 yaw_to_roll = L[1]->X_PJ.translation();
    if (std::abs(yaw_to_roll.x()) + std::abs(yaw_to_roll.y()) > kStructureTol)
      throw InputError("hip roll must lie on the hip-yaw axis");
    if (L[2]->X_PJ.translation().norm() > kStructureTol || L[5]->X_PJ.translation().norm() > kStructureTol)
      throw InputError("hip roll/pitch and ankle pitch/roll axes must intersect");
    const V3 knee = L[3]->X_PJ.translation(), ankle = L[4]->X_PJ.translation();
    if (std::abs(knee.x()) + std::abs(knee.y()) > kStructureTol ||
        std::abs(ankle.x()) + std::abs(ankle.y()) > kStructureTol)
      throw InputError("thigh and shank must be straight along −z");
    hip_point_T_[static_cast<std::size_t>(FootIndex(s))] = L[0]->X_PJ.translation() + yaw_to_roll;
    thigh_m_ = -knee.z();
    shank_m_ = -ankle.z();
    const std::string& foot = s == Side::kRight ? names.right_foot_link : names.left_foot_link;
    foot_link_[static_cast<std::size_t>(FootIndex(s))] = model_.LinkIndex(foot);
    if (foot_link_[static_cast<std::size_t>(FootIndex(s))] != model_.joints[static_cast<std::size_t>(L[5]->joint)].link)
      throw InputError("foot link '" + foot + "' is not the ankle-roll link");
  }
  const ModelLink& rf = model_.links[static_cast<std::size_t>(foot_link_[0])];
  if (rf.spheres.empty()) throw InputError("foot link has no contact spheres");
  ankle_height_m_ = 0.0;
  for (const ContactSphere& sph : rf.spheres) {
    sole_points_F_.push_back(sph.centre_L - V3(0, 0, sph.radius_m));
    ankle_height_m_ = std::max(ankle_height_m_, -(sph.centre_L.z() - sph.radius_m));
  }
}

void Kinematics::LinkPoses(const Iso3& X_T, const JointVector& q, std::vector<Iso3>* poses) const {
  poses->resize(model_.links.size());
  std::vector<double> qj(model_.joints.size(), 0.0);
  for (int i = 0; i < kNumServos; ++i) qj[static_cast<std::size_t>(servo_joints_[static_cast<std::size_t>(i)])] = q[i];
  (*poses)[0] = X_T;
  for (std::size_t i = 1; i < model_.links.size(); ++i) {
    const ModelLink& L = model_.links[i];
    Iso3 X_J = Iso3::Identity();
    X_J.linear() = Eigen::AngleAxisd(qj[static_cast<std::size_t>(L.joint)], L.axis_L).toRotationMatrix();
    (*poses)[i] = (*poses)[static_cast<std::size_t>(L.parent)] * L.X_PJ * X_J;
  }
}

V3 Kinematics::Com(const Iso3& X_T, const JointVector& q) const {
  thread_local std::vector<Iso3> poses;
  LinkPoses(X_T, q, &poses);
  V3 sum = V3::Zero();
  double m = 0.0;
  for (std::size_t i = 0; i < model_.links.size(); ++i) {
    sum += model_.links[i].mass_kg * (poses[i] * model_.links[i].com_L);
    m += model_.links[i].mass_kg;
  }
  return sum / m;
}

Iso3 Kinematics::FootPose(Side s, const Iso3& X_T, const JointVector& q) const {
  // Walk the six links of the leg only.
  Iso3 X = X_T;
  for (int k = 0; k < kJointsPerLeg; ++k) {
    const int j = servo_joints_[static_cast<std::size_t>(ServoIndex(s, k))];
    const ModelLink& L = model_.links[static_cast<std::size_t>(model_.joints[static_cast<std::size_t>(j)].link)];
    Iso3 X_J = Iso3::Identity();
    X_J.linear() = Eigen::AngleAxisd(q[ServoIndex(s, k)], L.axis_L).toRotationMatrix();
    X = X * L.X_PJ * X_J;
  }
  return X;
}

JointVector Kinematics::StaticTorques(const Iso3& X_T, const JointVector& q, Side support, const V3& grf_point,
                                      const V3& grf_W, double g) const {
  thread_local std::vector<Iso3> poses;
  LinkPoses(X_T, q, &poses);
  JointVector tau = JointVector::Zero();
  const V3 weight(0.0, 0.0, -g);
  for (Side s : {Side::kRight, Side::kLeft}) {
    // Walk the leg from the foot up, accumulating the distal subtree's force and its moment
    // about the origin; each joint then takes the moment about its own point.
    V3 force = V3::Zero(), moment = V3::Zero();
    if (s == support) {
      force += grf_W;
      moment += grf_point.cross(grf_W);
    }
    for (int k = kJointsPerLeg - 1; k >= 0; --k) {
      const int si = ServoIndex(s, k);
      const int link = model_.joints[static_cast<std::size_t>(servo_joints_[static_cast<std::size_t>(si)])].link;
      const ModelLink& L = model_.links[static_cast<std::size_t>(link)];
      const Iso3& X = poses[static_cast<std::size_t>(link)];
      const V3 f = L.mass_kg * weight;
      const V3 c = X * L.com_L;
      force += f;
      moment += c.cross(f);
      const V3 p = X.translation();
      const V3 axis = X.linear() * L.axis_L;
      tau[si] = -axis.dot(moment - p.cross(force));
    }
  }
  return tau;
}

bool Kinematics::LegIk(Side s, const Iso3& X_T, const Iso3& X_F, JointVector* q) const {
  const double A = thigh_m_, B = shank_m_;
  const V3 H = X_T * hip_point_T_[static_cast<std::size_t>(FootIndex(s))];
  const Mat3& R_F = X_F.linear();
  const V3 r = R_F.transpose() * (H - X_F.translation());  // ankle → hip, foot frame
  const double d_max = std::sqrt(A * A + B * B + 2.0 * A * B * std::cos(knee_min_rad_));
  const double d_min = std::abs(A - B) + 1e-6;
  bool saturated = false;
  double D = r.norm();
  if (D > d_max) { D = d_max; saturated = true; }
  if (D < d_min) { D = d_min; saturated = true; }
  const double knee = std::acos(std::clamp((D * D - A * A - B * B) / (2.0 * A * B), -1.0, 1.0));
  const double ankle_roll = std::atan2(r.y(), r.z());
  const double uz = std::copysign(std::hypot(r.y(), r.z()), r.z());
  const double ankle_pitch = std::atan2(-A * std::sin(knee), B + A * std::cos(knee)) - std::atan2(r.x(), uz);
  const Mat3 R_h = X_T.linear().transpose() * R_F * RotX(-ankle_roll) * RotY(-ankle_pitch - knee);
  const double hip_yaw = std::atan2(-R_h(0, 1), R_h(1, 1));
  const double hip_roll = std::atan2(R_h(2, 1), std::hypot(R_h(0, 1), R_h(1, 1)));
  const double hip_pitch = std::atan2(-R_h(2, 0), R_h(2, 2));
  const std::array<double, kJointsPerLeg> qs{hip_yaw, hip_roll, hip_pitch, knee, ankle_pitch, ankle_roll};
  for (int k = 0; k < kJointsPerLeg; ++k) {
    const int si = ServoIndex(s, k);
    const ModelJoint& J = model_.joints[static_cast<std::size_t>(servo_joints_[static_cast<std::size_t>(si)])];
    double v = qs[static_cast<std::size_t>(k)];
    if (J.upper_rad > J.lower_rad && (v < J.lower_rad || v > J.upper_rad)) {
      v = std::clamp(v, J.lower_rad, J.upper_rad);
      saturated = true;
    }
    (*q)[si] = v;
  }
  return saturated;
}

}  // namespace gaitproof::gtx3
