#include "plants/gtx3/robot_model.h"

#include <console_bridge/console.h>
#include <Eigen/Eigenvalues>
#include <sys/stat.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

#include "core/error.h"

namespace gaitproof::gtx3 {
namespace {

/// At most 200 characters of a message from the URDF library (it may quote the input).
std::string BoundedText(const std::string& text) {
  constexpr std::size_t kMax = 200;
  return text.size() <= kMax ? text : text.substr(0, kMax) + "...";
}

/// Refuses what is not a regular, readable file of at most kMaxUrdfBytes, or XML nested deeper
/// than kMaxUrdfDepth elements (the XML parser recurses per level), and returns its text.
std::string ReadUrdfText(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw InputError(path + ": cannot read the URDF (no such file)");
  if (!S_ISREG(st.st_mode)) throw InputError(path + ": the URDF is not a regular file");
  if (static_cast<std::uint64_t>(st.st_size) > kMaxUrdfBytes)
    throw InputError(path + ": the URDF is " + std::to_string(st.st_size) + " bytes (at most " +
                     std::to_string(kMaxUrdfBytes) + ")");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read the URDF");
  std::ostringstream text;
  text << in.rdbuf();
  const std::string s = text.str();
  int depth = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '<') continue;
    if (s.compare(i, 4, "<!--") == 0) {  // a comment
      const std::size_t e = s.find("-->", i + 4);
      if (e == std::string::npos) break;
      i = e + 2;
    } else if (s.compare(i, 9, "<![CDATA[") == 0) {
      const std::size_t e = s.find("]]>", i + 9);
      if (e == std::string::npos) break;
      i = e + 2;
    } else if (i + 1 < s.size() && (s[i + 1] == '?' || s[i + 1] == '!')) {
      continue;  // a declaration or processing instruction: no element
    } else if (i + 1 < s.size() && s[i + 1] == '/') {
      --depth;
    } else {
      const std::size_t e = s.find('>', i);
      if (e == std::string::npos) break;
      if (s[e - 1] != '/' && ++depth > kMaxUrdfDepth)
        throw InputError(path + ": the URDF nests elements more than " + std::to_string(kMaxUrdfDepth) +
                         " deep");
      i = e;
    }
  }
  return s;
}

/// Collects what urdfdom reports while it parses (it logs an error and goes on with a changed
/// model: a dropped inertial, a dropped collision).
class ParseLog final : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error_.empty()) first_error_ = text;
  }
  const std::string& first_error() const { return first_error_; }

 private:
  std::string first_error_;
};

/// urdfdom links a link to its children by shared_ptr, so joints that close a loop make a
/// cycle it never frees; clearing the children of every link when the model is dropped breaks it.
struct BreakChildCycles {
  urdf::ModelInterfaceSharedPtr model;
  ~BreakChildCycles() {
    if (!model) return;
    for (auto& entry : model->links_)
      if (entry.second) {
        entry.second->child_links.clear();
        entry.second->child_joints.clear();
      }
  }
};

/// urdf::parseURDF with its log captured: any error it reports is an InputError naming the file.
/// `guard` breaks the returned model's child cycles when it goes, also when an error urdfdom
/// logged with a model returned is thrown here (a loop then leaked; found by fuzz_urdf).
urdf::ModelInterfaceSharedPtr ParseUrdf(const std::string& path, const std::string& text, BreakChildCycles& guard) {
  static std::mutex mutex;  // the log handler is process-wide
  const std::lock_guard<std::mutex> lock(mutex);
  ParseLog log;
  console_bridge::OutputHandler* previous = console_bridge::getOutputHandler();
  console_bridge::useOutputHandler(&log);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(text);
  } catch (...) {
    console_bridge::useOutputHandler(previous);
    throw InputError(path + ": cannot parse the URDF");
  }
  console_bridge::useOutputHandler(previous);
  guard.model = model;
  if (!log.first_error().empty()) throw InputError(path + ": " + BoundedText(log.first_error()));
  if (!model) throw InputError(path + ": cannot parse the URDF");
  return model;
}

bool Finite(double x) { return std::isfinite(x); }

/// A pose's translation within kMaxUrdfLength_m and finite rotation.
void CheckPose(const urdf::Pose& p, const std::string& where, const std::function<void(const std::string&)>& fail) {
  double r = 0, pi = 0, y = 0;
  p.rotation.getRPY(r, pi, y);
  for (double v : {p.position.x, p.position.y, p.position.z})
    if (!Finite(v) || std::abs(v) > kMaxUrdfLength_m)
      fail(where + ": origin xyz must be finite and within " + std::to_string(kMaxUrdfLength_m) + " m");
  for (double v : {r, pi, y, p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w})
    if (!Finite(v)) fail(where + ": origin rpy must be finite");
}

/// Every value of link `ul` the plant uses: mass, COM, inertia (positive definite, principal
/// moments obeying the triangle inequality), collision spheres.
void CheckLink(const urdf::Link& ul, const std::function<void(const std::string&)>& fail) {
  const std::string where = "link '" + ul.name + "'";
  if (ul.inertial) {
    const urdf::Inertial& in = *ul.inertial;
    CheckPose(in.origin, where + " inertial", fail);
    if (!Finite(in.mass) || in.mass < 0.0 || in.mass > kMaxUrdfLinkMass_kg)
      fail(where + ": mass must be finite, in [0, " + std::to_string(kMaxUrdfLinkMass_kg) + "] kg");
    for (double v : {in.ixx, in.ixy, in.ixz, in.iyy, in.iyz, in.izz})
      if (!Finite(v) || std::abs(v) > kMaxUrdfInertia_kgm2)
        fail(where + ": inertia entries must be finite, within " + std::to_string(kMaxUrdfInertia_kgm2) + " kg m^2");
    if (in.mass > 0.0) {
      Mat3 I;
      I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      const Eigen::Vector3d e = Eigen::SelfAdjointEigenSolver<Mat3>(I, Eigen::EigenvaluesOnly).eigenvalues();
      const double tol = 1e-9 * e.cwiseAbs().maxCoeff();
      if (!(e.minCoeff() > 0.0)) fail(where + ": inertia must be positive definite");
      if (e(0) + e(1) < e(2) - tol || e(0) + e(2) < e(1) - tol || e(1) + e(2) < e(0) - tol)
        fail(where + ": inertia principal moments must satisfy the triangle inequality");
    }
  }
  for (const auto& col : ul.collision_array) {
    if (!col) continue;
    CheckPose(col->origin, where + " collision", fail);
    if (!col->geometry) fail(where + ": a <collision> without <geometry>");
    if (col->geometry->type != urdf::Geometry::SPHERE) continue;
    const double r = std::static_pointer_cast<urdf::Sphere>(col->geometry)->radius;
    if (!Finite(r) || r <= 0.0 || r > kMaxUrdfLength_m)
      fail(where + ": sphere radius must be finite and in (0, " + std::to_string(kMaxUrdfLength_m) + "] m");
  }
}

/// A moving joint's axis, limits and effort.
void CheckJoint(const urdf::Joint& j, const std::function<void(const std::string&)>& fail) {
  const std::string where = "joint '" + j.name + "'";
  CheckPose(j.parent_to_joint_origin_transform, where, fail);
  if (j.type != urdf::Joint::REVOLUTE && j.type != urdf::Joint::CONTINUOUS) return;
  const double n = std::sqrt(j.axis.x * j.axis.x + j.axis.y * j.axis.y + j.axis.z * j.axis.z);
  if (!Finite(n) || n < 1e-9) fail(where + ": axis must be finite and non-zero");
  if (j.type == urdf::Joint::REVOLUTE) {
    if (!j.limits) fail(where + ": a revolute joint needs <limit>");
    if (!Finite(j.limits->lower) || !Finite(j.limits->upper) || !(j.limits->lower < j.limits->upper))
      fail(where + ": limits must be finite with lower < upper");
  }
  if (j.limits && (!Finite(j.limits->effort) || j.limits->effort <= 0.0))
    fail(where + ": effort must be finite and positive");
}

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
  BreakChildCycles break_cycles;
  const urdf::ModelInterfaceSharedPtr urdf_model = ParseUrdf(urdf_path, ReadUrdfText(urdf_path), break_cycles);
  RobotModel model;
  const std::function<void(const std::string&)> fail = [&](const std::string& what) {
    throw InputError(urdf_path + ": " + what);
  };
  if (urdf_model->links_.size() > kMaxUrdfLinks)
    fail(std::to_string(urdf_model->links_.size()) + " links (at most " + std::to_string(kMaxUrdfLinks) + ")");
  for (const auto& [name, link] : urdf_model->links_)
    if (link) CheckLink(*link, fail);
  for (const auto& [name, joint] : urdf_model->joints_)
    if (joint) CheckJoint(*joint, fail);
  std::set<std::string> visited;  // a link reached twice closes a loop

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
    if (!visited.insert(ul.name).second) fail("link '" + ul.name + "' is reached twice: the joints close a loop");
    model.frames.push_back({ul.name, t, X_TL});
    for (const auto& cj : ul.child_joints) {
      const urdf::LinkConstSharedPtr child_ptr = urdf_model->getLink(cj->child_link_name);
      if (!child_ptr) fail("joint '" + cj->name + "' names no link '" + cj->child_link_name + "'");
      const urdf::Link& child = *child_ptr;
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
