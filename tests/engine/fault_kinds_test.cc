// Distributions, fault types and trigger forms held as types (engine/campaign.h): each written
// form loads into its alternative and is written back as it was read.
#include <catch2/catch.hpp>

#include "engine/campaign.h"
#include "engine/loop_pieces_util.h"

using namespace gaitproof;
using gaitproof::testing::PieceCampaign;

namespace {

Distribution Dist(const std::string& yaml) {
  Distribution d;
  d.Load(ParseYamlText(yaml, "d"));
  return d;
}

fault::Written WrittenOf(const std::string& yaml) {
  fault::Written w;
  LoadValue(ParseYamlText(yaml, "f"), w, Range::Any());
  return w;
}

}  // namespace

TEST_CASE("Each distribution law loads into its alternative and writes back what was read") {
  const Distribution fixed = Dist("2.5");
  CHECK(fixed.Is<dist::Fixed>());
  CHECK(fixed.KindName() == std::string("fixed"));
  CHECK(fixed.Min() == 2.5);
  CHECK(fixed.Max() == 2.5);
  const Distribution u = Dist("{uniform: [-1, 3]}");
  CHECK(u.Is<dist::Uniform>());
  CHECK(u.Min() == -1.0);
  CHECK(u.Max() == 3.0);
  const Distribution n = Dist("{normal: {mean: 1, std: 0.5, max: 2}}");
  CHECK(n.Is<dist::Normal>());
  CHECK(n.KindName() == std::string("normal"));
  CHECK(n.Min() == -std::numeric_limits<double>::infinity());
  CHECK(n.Max() == 2.0);
  const Distribution ch = Dist("{choice: [4, -2, 7]}");
  CHECK(ch.Is<dist::Choice>());
  CHECK(ch.Min() == -2.0);
  CHECK(ch.Max() == 7.0);
  for (const Distribution* d : {&fixed, &u, &n, &ch}) {
    Distribution back;
    back.Load(ParseYamlText(d->ToJson().dump(), "json"));
    CHECK(back.ToJson() == d->ToJson());
    CHECK(back.KindName() == std::string(d->KindName()));
  }
  CHECK(n.ToJson() == nlohmann::json{{"normal", {{"mean", 1.0}, {"std", 0.5}, {"max", 2.0}}}});
  CHECK(Distribution::Uniform(0.0, 2.0).ToJson() == nlohmann::json{{"uniform", {0.0, 2.0}}});
}

TEST_CASE("Each fault type loads into its alternative and is written back unchanged") {
  const Campaign c = PieceCampaign(
      "kinds_types",
      "faults:\n"
      "  - {channel: push.com, trigger: {at_s: 1}, magnitude_N: 5, direction_deg: {uniform: [0, 360]}, profile: half_sine}\n"
      "  - {channel: command.zmp, type: off, trigger: {from_s: 1}}\n"
      "  - {channel: command.zmp, type: dropout, trigger: {from_s: 1}}\n"
      "  - {channel: command.zmp, type: stuck, trigger: {from_s: 1}}\n"
      "  - {channel: command.zmp, type: bias, offset: [0.01, 0.02], trigger: {from_s: 1}}\n"
      "  - {channel: command.zmp, type: scale, factor: 0.5, trigger: {from_s: 1}}\n"
      "  - {channel: feedback.com, type: noise, std: 0.001, trigger: {from_s: 1}}\n"
      "  - {channel: feedback.com, type: delay, delay_s: 0.016, trigger: {from_s: 1}}\n"
      "  - {channel: command.step, type: intermittent, period_s: 0.2, duty: 0.5, trigger: {from_s: 1}}\n"
      "  - {channel: command.step, type: non_finite, trigger: {from_s: 3}, probability: 0.1}\n");
  const std::vector<std::string> names = {"push",  "off",   "dropout", "stuck",        "bias",
                                          "scale", "noise", "delay",   "intermittent", "non_finite"};
  REQUIRE(c.faults.size() == names.size());
  for (std::size_t i = 0; i < names.size(); ++i) {
    CHECK(c.faults[i].TypeName() == names[i]);
    CHECK(c.faults[i].params.index() == (i <= 1 ? i : i - 1));  // dropout is off
    CHECK(c.faults[i].stray_keys.empty());
    CHECK(c.faults[i].missing_keys.empty());
  }
  CHECK(c.faults[0].push().profile == "half_sine");
  CHECK(std::get<fault::Bias>(c.faults[4].params).offset.components.size() == 2);
  CHECK(std::get<fault::Intermittent>(c.faults[8].params).duty.Max() == 0.5);
  // Written back and read again: the same resolved campaign, key for key.
  const nlohmann::json resolved = ResolvedJson(c);
  CHECK(ResolvedJson(LoadResolvedCampaign(resolved, "resolved")) == resolved);
  // What every earlier build wrote for a fault that is not a push: the push defaults too.
  CHECK(resolved["faults"][4]["pulse_s"] == nlohmann::json{{"fixed", 0.05}});
  CHECK(resolved["faults"][4]["force_N"]["x"] == nlohmann::json{{"fixed", 0.0}});
  CHECK(!resolved["faults"][4].contains("factor"));
  CHECK(resolved["faults"][2]["type"] == "dropout");
  CHECK(!resolved["faults"][0].contains("type"));
}

TEST_CASE("The keys a fault type does not take, and those it needs, are kept in order for validation") {
  FaultSpec f;
  f.FromWritten(WrittenOf("{channel: command.zmp, type: bias, trigger: {}, duty: 0.5, magnitude_N: 3}"));
  CHECK(f.TypeName() == std::string("bias"));
  CHECK(f.stray_keys == std::vector<std::string>{"magnitude_N", "duty"});
  CHECK(f.missing_keys == std::vector<std::string>{"offset"});
  FaultSpec g;
  g.FromWritten(WrittenOf("{channel: command.step, type: intermittent, trigger: {}, duty: 0.5}"));
  CHECK(g.stray_keys.empty());
  CHECK(g.missing_keys == std::vector<std::string>{"period_s"});
  FaultSpec p;
  p.FromWritten(WrittenOf("{channel: push.com, trigger: {}, pulse_s: 0.05, offset: 1}"));  // pulse_s as default
  CHECK(p.IsPush());
  CHECK(p.stray_keys == std::vector<std::string>{"offset"});
}

TEST_CASE("A push trigger's form is the one its keys give") {
  auto form = [](const std::string& yaml) {
    TriggerSpec t;
    LoadValue(ParseYamlText(yaml, "t"), t, Range::Any());
    return t.Form();
  };
  CHECK(std::get<TriggerSpec::Once>(form("{at_s: 2.5}")).at_s == 2.5);
  CHECK(std::holds_alternative<TriggerSpec::EveryStep>(form("{every: step}")));
  CHECK(std::holds_alternative<TriggerSpec::EveryGaitCycle>(form("{every: gait_cycle, from_s: 4.8}")));
  CHECK(std::get<TriggerSpec::EveryPeriod>(form("{every: period, period_s: 0.7}")).period_s == 0.7);
  CHECK(std::holds_alternative<TriggerSpec::OnGaitState>(form("{support: left}")));
  CHECK(std::holds_alternative<TriggerSpec::OnGaitState>(form("{step: 2}")));
  TriggerSpec t;
  LoadValue(ParseYamlText("{support: double, phase: [0.1, 0.5]}", "t"), t, Range::Any());
  CHECK(t.gait.support == GaitCondition::Support::kDouble);
  CHECK(ToJson(t)["support"] == "double");
  CHECK(!ToJson(TriggerSpec{}).contains("support"));
  CHECK(ToJson(TriggerSpec{})["every"] == "none");
  CHECK_THROWS_WITH(LoadValue(ParseYamlText("{support: both}", "t"), t, Range::Any()),
                    Catch::Contains("expected one of: any, single, double, left, right; got 'both'"));
}
