#pragma once
/// The robot spec (spec/robots/*.yaml): physical, gait and limit parameters shared by the
/// controller, the plants and the monitors. Defaults are the GTX-III values of
/// docs/controller.md §10 and docs/plants.md §2.2; nothing numeric is buried in code paths.
#include <map>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/types.h"

namespace gaitproof {

/// A closed interval [lo, hi] read from a two-element YAML list.
struct Interval {
  double lo{0.0};
  double hi{0.0};
  bool Contains(double v) const { return v >= lo && v <= hi; }
  double Clamp(double v) const { return v < lo ? lo : (v > hi ? hi : v); }
  void Load(const ConfigNode& n);
  nlohmann::json ToJson() const { return nlohmann::json::array({lo, hi}); }
};

/// Foot sole rectangle. The ankle is `ankle_forward_of_centre_m` forward of the sole centre,
/// so in {A} the sole spans x ∈ [−L/2 − a, L/2 − a], y ∈ [−W/2, W/2].
struct FootSpec {
  double length_m{0.14};
  double width_m{0.08};
  double ankle_forward_of_centre_m{0.01};

  double x_back() const { return -0.5 * length_m - ankle_forward_of_centre_m; }
  double x_front() const { return 0.5 * length_m - ankle_forward_of_centre_m; }
  double y_right() const { return -0.5 * width_m; }
  double y_left() const { return 0.5 * width_m; }

  template <class A>
  void Visit(A& a) {
    a.Field("length_m", length_m, Range::Positive());
    a.Field("width_m", width_m, Range::Positive());
    a.Field("ankle_forward_of_centre_m", ankle_forward_of_centre_m, Range::Any());
  }
};

/// Gait design parameters (docs/controller.md §4, §10). The paper's α and φ and the maximum lateral
/// speed are derived from these by DeriveGait().
struct GaitDesign {
  double step_time_s{0.8};      ///< nominal support-switch interval T_nom = 2τ at v_y = 0
  double beta_m{0.05};          ///< β: lateral exchange location at v_y = 0 (half the step width)
  double delta_m{0.075};        ///< δ: lateral exchange location at the maximum lateral speed
  double vx_max_mps{0.125};     ///< maximum forward speed (sets φ)
  double vyaw_max_radps{0.1875};///< turning rate at which the opening step yaws by γ
  double pendulum_constant_radps{0.0};  ///< C; 0 means the geometric sqrt(g/z0)

  template <class A>
  void Visit(A& a) {
    a.Field("step_time_s", step_time_s, Range::Positive());
    a.Field("beta_m", beta_m, Range::Positive());
    a.Field("delta_m", delta_m, Range::Positive());
    a.Field("vx_max_mps", vx_max_mps, Range::Positive());
    a.Field("vyaw_max_radps", vyaw_max_radps, Range::Positive());
    a.Field("pendulum_constant_radps", pendulum_constant_radps, Range::NonNegative());
  }
};

/// Clamps and feasibility limits (docs/controller.md §9, §10 item 7). Lateral quantities are
/// mirrored: they bound λ·Z_y and λ·L_y.
struct LimitsSpec {
  Interval zmp_x_m{-0.03, 0.03};
  Interval zmp_y_m{-0.015, 0.015};      ///< bounds on λ·Z_y (inner negative, outer positive)
  Interval step_width_m{0.06, 0.16};    ///< bounds on λ·L_y
  double step_length_max_m{0.12};       ///< |L_x|
  Interval step_time_s{0.4, 1.2};       ///< total support duration
  double t_eps_s{0.02};                 ///< hold the ZMP outputs when T̆ or dT is below this
  double step_yaw_max_rad{0.3};         ///< γ = ψ_max
  double com_x_max_m{0.0};              ///< optional sagittal bound for timing; 0 = off

  template <class A>
  void Visit(A& a) {
    a.Field("zmp_x_m", zmp_x_m);
    a.Field("zmp_y_m", zmp_y_m);
    a.Field("step_width_m", step_width_m);
    a.Field("step_length_max_m", step_length_max_m, Range::Positive());
    a.Field("step_time_s", step_time_s);
    a.Field("t_eps_s", t_eps_s, Range::NonNegative());
    a.Field("step_yaw_max_rad", step_yaw_max_rad, Range::NonNegative());
    a.Field("com_x_max_m", com_x_max_m, Range::NonNegative());
  }
};

/// Plant-specific sections of the robot spec (e.g. `multibody:`, read by plants/gtx3): every
/// top-level key that is a map and not one of RobotSpec's own. Kept as the YAML they were read
/// from, with file and key path, so that the plant owning a section loads and validates it
/// with errors naming both (core knows neither the sections' names nor their types; the
/// engine refuses a section no plant claims).
struct PlantSections {
  std::map<std::string, ConfigNode> sections;
  /// The section `key`; an undefined node (all defaults) with that key path when absent.
  ConfigNode Get(const std::string& key) const;
  bool Has(const std::string& key) const { return sections.count(key) > 0; }
};

struct RobotSpec {
  std::string name{"gtx3"};
  double mass_kg{4.8};
  double com_height_m{0.256};   ///< z0 of the LIPM
  double gravity_mps2{9.81};
  FootSpec foot;
  GaitDesign gait;
  LimitsSpec limits;
  PlantSections plant_sections; ///< loaded and validated by the plants that own them

  template <class A>
  void Visit(A& a) {
    a.Field("name", name);
    a.Field("mass_kg", mass_kg, Range::Positive());
    a.Field("com_height_m", com_height_m, Range::Positive());
    a.Field("gravity_mps2", gravity_mps2, Range::Positive());
    a.Field("foot", foot);
    a.Field("gait", gait);
    a.Field("limits", limits);
  }

  /// Strict load of the fields above; any other key that holds a map is a plant section.
  void Load(const ConfigNode& n);
  /// The fields above and the plant sections as written (plants resolve theirs; see
  /// engine/campaign.h RobotRef).
  nlohmann::json ToJson() const;

  /// Cross-field checks after loading (e.g. α < β). Throws InputError naming `origin`.
  void Validate(const std::string& origin) const;
};

/// The paper's gait constants, derived from a RobotSpec (docs/controller.md §10).
struct GaitParameters {
  double C{0.0};          ///< pendulum constant ω0 [1/s]
  double tau0{0.0};       ///< τ at v_y = 0 (half the nominal step time) [s]
  double alpha{0.0};      ///< α = β / cosh(C τ0) [m]
  double beta{0.0};       ///< β [m]
  double delta{0.0};      ///< δ [m]
  double phi{0.0};        ///< φ = C τ0 v_x^max / sinh(C τ0) [m/s]
  double vx_max{0.0};     ///< [m/s]
  double vy_max{0.0};     ///< (δ − β)/(τ(δ) + τ(β)) [m/s]
  double vyaw_max{0.0};   ///< [rad/s]
  double gamma{0.0};      ///< maximum step yaw [rad]
};

GaitParameters DeriveGait(const RobotSpec& spec);

/// Loads and validates a robot spec file.
RobotSpec LoadRobotSpec(const std::string& file);

}  // namespace gaitproof
