// The semi-implicit stepper's hot loop allocates nothing: every call a closed-loop tick makes
// on the multibody model (servo targets, pushes, stepping, IMU, contacts, poses) is counted
// against the C allocator, which this executable interposes (glibc's malloc family, which
// operator new and Eigen's aligned allocator both reach). Sanitizer builds bring their own
// allocator, so there the interposition and this test are compiled out.
#include <catch2/catch.hpp>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define GP_ALLOC_COUNTING 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define GP_ALLOC_COUNTING 0
#endif
#endif
#ifndef GP_ALLOC_COUNTING
#if defined(__GLIBC__) || defined(__linux__)
#define GP_ALLOC_COUNTING 1
#else
#define GP_ALLOC_COUNTING 0
#endif
#endif

#if GP_ALLOC_COUNTING
#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <vector>

#include "core/robot_spec.h"
#include "plants/gtx3/kinematics.h"
#include "plants/gtx3/multibody.h"
#include "plants/gtx3/pattern_generator.h"

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);
}

namespace {
std::atomic<long> g_allocations{0};
thread_local bool t_counting = false;
void Count() {
  if (t_counting) g_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

extern "C" {
void* malloc(std::size_t n) {
  Count();
  return __libc_malloc(n);
}
void* calloc(std::size_t k, std::size_t n) {
  Count();
  return __libc_calloc(k, n);
}
void* realloc(void* p, std::size_t n) {
  Count();
  return __libc_realloc(p, n);
}
void* memalign(std::size_t a, std::size_t n) {
  Count();
  return __libc_memalign(a, n);
}
void* aligned_alloc(std::size_t a, std::size_t n) {
  Count();
  return __libc_memalign(a, n);
}
int posix_memalign(void** out, std::size_t a, std::size_t n) {
  Count();
  void* p = __libc_memalign(a, n);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
void free(void* p) { __libc_free(p); }
}

using namespace gaitproof;
using namespace gaitproof::gtx3;

TEST_CASE("gtx3 semi-implicit stepper's hot loop allocates nothing", "[gtx3][integrator]") {
  const Gtx3RobotSpec spec = LoadGtx3RobotSpec(std::string(GAITPROOF_SOURCE_DIR) + "/spec/robots/gtx3.yaml");
  REQUIRE(spec.multibody.integrator.method == "semi_implicit");
  const Kinematics kin(LoadRobotModel(std::string(GAITPROOF_SOURCE_DIR) + "/" + spec.multibody.urdf),
                       spec.multibody.names, spec.multibody.pattern.knee_min_rad);
  PatternGenerator pg(kin, spec);
  pg.Reset(Side::kRight, Vec2(0.0, 0.05), Vec2(0, 0), Vec2(0.0, 0.1));
  const JointVector q0 = pg.PostureNow();
  Multibody mb(kin, spec.multibody, spec.gravity_mps2);
  mb.SetState(0.0, pg.torso_A(), V3::Zero(), V3::Zero(), q0, JointVector::Zero());
  std::vector<SphereContact> contacts;
  contacts.reserve(256);
  // A tick as the plant makes it: new targets, a push edge, IMU samples, stepping, reading.
  // No test macro runs while counting (they may allocate): failures are collected and checked after.
  double sink = 0.0;
  bool ok = true;
  auto tick = [&](int k) {
    JointVector target = q0;
    for (int i = 0; i < kNumServos; ++i) target[i] += 0.03 * std::sin(0.05 * k + i);
    mb.SetServoTargets(target);
    mb.SetPushForce(k % 20 < 5 ? V3(6.0, -4.0, 1.0) : V3::Zero());
    const double t0 = mb.time_s();
    for (int s = 1; s <= 4; ++s) {
      ok = ok && mb.StepTo(t0 + 0.002 * s) == SolverStatus::kOk;
      const ImuIdeal imu = mb.Imu();
      sink += imu.specific_force_mps2.z();
    }
    ok = ok && mb.StepTo(t0 + 0.0085, t0 + 0.0085) == SolverStatus::kOk;
    mb.Contacts(&contacts);
    sink += mb.Com().z() + mb.ComVelocity().x() + mb.q()[3] + mb.qdot()[3] + mb.TorsoPose().translation().z() +
            mb.LinkPose(kin.foot_link(Side::kLeft)).translation().x() + static_cast<double>(contacts.size());
  };
  for (int k = 0; k < 20; ++k) tick(k);  // warm up: settle onto the floor
  REQUIRE(ok);
  REQUIRE(!contacts.empty());
  const long before_steps = mb.counters().integrator_steps;
  g_allocations = 0;
  t_counting = true;
  for (int k = 20; k < 80; ++k) tick(k);
  t_counting = false;
  const long allocations = g_allocations.load();
  REQUIRE(ok);
  INFO("steps " << mb.counters().integrator_steps - before_steps << ", contacts " << contacts.size() << ", sink "
                << sink);
  CHECK(mb.counters().integrator_steps - before_steps > 400);
  CHECK(allocations == 0);
  // The counter works: an allocation while counting is seen.
  t_counting = true;
  std::vector<double>* v = new std::vector<double>(16);
  t_counting = false;
  delete v;
  CHECK(g_allocations.load() >= 2);
}
#endif
