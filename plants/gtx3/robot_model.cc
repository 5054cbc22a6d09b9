#include "plants/gtx3/robot_model.h"

#include <urdf_parser/urdf_parser.h>

#include <functional>
#include <map>

#include "core/error.h"

namespace gaitproof::gtx3 {
namespace {

Iso3 ToIso(const urdf::Pose& p) {
  double x = 0, y = 0, z = 0, w = 1;
  p.rotation.getQuaternion(x, y, z, w);
  Iso3 X = Iso3::Identity();
  X.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  X.translation() = V3(p.position.x, p.position.y, p.position.z);
  return X;
}

}  // namespace

int RobotModel::LinkIndex(const std::string& name) const {
  for (std::size_t i = 0; i < links.size(); ++i)
    if (links[i].name == name) return static_cast<int>(i);
  throw InputError("robot model: no link '" + name + "'");
}

int RobotModel::JointIndex(const std::string& name) const {
  for (std::size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == name) return static_cast<int>(i);
  throw InputError("robot model: no revolute joint '" + name + "'");
}

const ModelFrame& RobotModel::Frame(const std::string& name) const {
  for (const ModelFrame& f : frames)
    if (f.name == name) return f;
  throw InputError("robot model: no frame '" + name + "'");
}

double RobotModel::TotalMass() const {
  double m = 0.0;
  for (const ModelLink& l : links) m += l.mass_kg;
  return m;
}

RobotModel LoadRobotModel(const std::string& urdf_path) {
  const urdf::ModelInterfaceSharedPtr urdf_model = urdf::parseURDFFile(urdf_path);
  if (!urdf_model) throw InputError(urdf_path + ": cannot parse the URDF");
  RobotModel model;
  auto fail = [&](const std::string& what) { throw InputError(urdf_path + ": " + what); };

  // Adds the mass, COM, inertia and spheres of `ul` (pose X_TL on target link t) to link t.
  auto lump = [&](int t, const urdf::Link& ul, const Iso3& X_TL) {
    ModelLink& L = model.links[static_cast<std::size_t>(t)];
    if (ul.inertial) {
      const urdf::Inertial& in = *ul.inertial;
      const Iso3 X_TC = X_TL * ToIso(in.origin);
      Mat3 I_C;
      I_C << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      const Mat3 I_T = X_TC.linear() * I_C * X_TC.linear().transpose();
      const double m_new = in.mass;
      const double m_old = L.mass_kg;
      const double m_sum = m_old + m_new;
      if (m_sum > 0.0) {
        const V3 c_new = X_TC.translation();
        const V3 c_sum = (m_old * L.com_L + m_new * c_new) / m_sum;
        auto shift = [](const Mat3& I, double m, const V3& d) {  // parallel-axis theorem
          return Mat3(I + m * (d.squaredNorm() * Mat3::Identity() - d * d.transpose()));
        };
        L.inertia_com_L = shift(L.inertia_com_L, m_old, L.com_L - c_sum) + shift(I_T, m_new, c_new - c_sum);
        L.com_L = c_sum;
        L.mass_kg = m_sum;
      }
    }
    for (const auto& col : ul.collision_array) {
      if (!col || !col->geometry || col->geometry->type != urdf::Geometry::SPHERE) continue;
      const auto sph = std::static_pointer_cast<urdf::Sphere>(col->geometry);
      ContactSphere s;
      s.centre_L = X_TL * ToIso(col->origin).translation();
      s.radius_m = sph->radius;
      L.spheres.push_back(s);
    }
  };

  std::function<void(const urdf::Link&, int, const Iso3&)> visit;
  // Visits the children of URDF link `ul`, which sits on model link `t` at pose X_TL.
  visit = [&](const urdf::Link& ul, int t, const Iso3& X_TL) {
    model.frames.push_back({ul.name, t, X_TL});
    for (const auto& cj : ul.child_joints) {
      const urdf::Link& child = *urdf_model->getLink(cj->child_link_name);
      const Iso3 X_TJ = X_TL * ToIso(cj->parent_to_joint_origin_transform);
      if (cj->type == urdf::Joint::FIXED) {
        lump(t, child, X_TJ);
        visit(child, t, X_TJ);
      } else if (cj->type == urdf::Joint::REVOLUTE || cj->type == urdf::Joint::CONTINUOUS) {
        ModelLink L;
        L.name = child.name;
        L.parent = t;
        L.X_PJ = X_TJ;
        L.axis_L = V3(cj->axis.x, cj->axis.y, cj->axis.z).normalized();
        L.joint = static_cast<int>(model.joints.size());
        model.links.push_back(L);
        const int c = static_cast<int>(model.links.size()) - 1;
        ModelJoint J;
        J.name = cj->name;
        J.link = c;
        if (cj->limits) {
          J.lower_rad = cj->limits->lower;
          J.upper_rad = cj->limits->upper;
          J.effort_Nm = cj->limits->effort;
        }
        model.joints.push_back(J);
        lump(c, child, Iso3::Identity());
        visit(child, c, Iso3::Identity());
      } else {
        fail("joint '" + cj->name + "' has an unsupported type (revolute, continuous, fixed only)");
      }
    }
  };
  const urdf::Link& root = *urdf_model->getRoot();
  ModelLink base;
  base.name = root.name;
  model.links.push_back(base);
  lump(0, root, Iso3::Identity());
  visit(root, 0, Iso3::Identity());
  for (const ModelLink& L : model.links)
    if (!(L.mass_kg > 0.0)) fail("link '" + L.name + "' moves and has no mass");
  return model;
}

}  // namespace gaitproof::gtx3
