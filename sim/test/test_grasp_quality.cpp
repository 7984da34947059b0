// Known answers and properties of the Ferrari-Canny epsilon (issue 6, "Quality").
#include <cmath>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../src/wrench_epa.hpp"
#include "medial_grasp/sim/grasp_quality.hpp"

namespace medial_grasp {
namespace {

constexpr double kTol = 1e-6;
constexpr double kPi = 3.14159265358979323846;

// The L-infinity reference (qhull on the explicit Minkowski sum) is slow; tests of L1 skip it.
QualityOptions l1_only() {
  QualityOptions o;
  o.compute_linf = false;
  return o;
}

Contact make_contact(const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
  Contact c;
  c.position = p;
  c.normal = n;
  return c;
}

// Contacts on a sphere of radius r about `centre`, pressing towards the centre.
std::vector<Contact> sphere_contacts(const std::vector<Eigen::Vector3d>& directions, double r,
                                     const Eigen::Vector3d& centre = Eigen::Vector3d::Zero()) {
  std::vector<Contact> out;
  for (const auto& d : directions) {
    const Eigen::Vector3d u = d.normalized();
    out.push_back(make_contact(centre + r * u, -u));
  }
  return out;
}

std::vector<Eigen::Vector3d> axis_directions() {
  return {Eigen::Vector3d::UnitX(),  -Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
          -Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(),  -Eigen::Vector3d::UnitZ()};
}

// Both implementations must give the expected value.
void expect_epsilon(const std::vector<Contact>& contacts, const Eigen::Vector3d& com, double r_max,
                    double expected, const std::string& what) {
  const GraspQuality fast = evaluate_grasp_quality(contacts, com, r_max, l1_only());
  const GraspQuality ref = evaluate_grasp_quality_qhull(contacts, com, r_max, l1_only());
  EXPECT_NEAR(fast.epsilon, expected, kTol) << what << " (fast path)";
  EXPECT_NEAR(ref.epsilon, expected, kTol) << what << " (qhull)";
  EXPECT_EQ(fast.force_closure, expected > 1e-9) << what;
  EXPECT_EQ(ref.force_closure, expected > 1e-9) << what;
}

TEST(FrictionCone, FollowsTheProjectConvention) {
  const Eigen::Vector3d n(0.0, 0.0, 2.0);
  const std::vector<Eigen::Vector3d> edges = friction_cone_edges(n, 0.5, 8);
  ASSERT_EQ(edges.size(), 8u);
  // n = z, a = x (|n_x| < 0.9): t1 = z x x = y, t2 = z x y = -x.
  EXPECT_TRUE(edges[0].isApprox(Eigen::Vector3d(0.0, 0.5, 1.0), 1e-12));
  EXPECT_TRUE(edges[2].isApprox(Eigen::Vector3d(-0.5, 0.0, 1.0), 1e-12));
  EXPECT_TRUE(edges[4].isApprox(Eigen::Vector3d(0.0, -0.5, 1.0), 1e-12));
  const double s = 0.5 / std::sqrt(2.0);
  EXPECT_TRUE(edges[1].isApprox(Eigen::Vector3d(-s, s, 1.0), 1e-12));
  for (const auto& e : edges) EXPECT_NEAR(e.z(), 1.0, 1e-15);  // unit normal component
  // |n_x| >= 0.9: a = y; n = x gives t1 = x x y = z, t2 = x x z = -y.
  const std::vector<Eigen::Vector3d> ex = friction_cone_edges(Eigen::Vector3d::UnitX(), 0.5, 4);
  EXPECT_TRUE(ex[0].isApprox(Eigen::Vector3d(1.0, 0.0, 0.5), 1e-12));
  EXPECT_TRUE(ex[1].isApprox(Eigen::Vector3d(1.0, -0.5, 0.0), 1e-12));
}

TEST(FrictionCone, RejectsBadNormalsAndOptions) {
  EXPECT_THROW(friction_cone_edges(Eigen::Vector3d::Zero(), 0.5, 8), std::invalid_argument);
  EXPECT_THROW(friction_cone_edges(Eigen::Vector3d(NAN, 0.0, 1.0), 0.5, 8), std::invalid_argument);
  EXPECT_THROW(friction_cone_edges(Eigen::Vector3d::UnitZ(), -0.1, 8), std::invalid_argument);
  EXPECT_THROW(friction_cone_edges(Eigen::Vector3d::UnitZ(), 0.5, 0), std::invalid_argument);
}

TEST(ContactWrenches, TorqueIsScaledByMaxRadius) {
  const std::vector<Contact> c{make_contact({2.0, 0.0, 1.0}, {-1.0, 0.0, 0.0})};
  const Eigen::Vector3d com(0.0, 0.0, 1.0);
  const auto w = contact_wrenches(c, com, 4.0);
  ASSERT_EQ(w.cols(), 8);
  const std::vector<Eigen::Vector3d> f = friction_cone_edges({-1.0, 0.0, 0.0}, 0.5, 8);
  for (int j = 0; j < 8; ++j) {
    EXPECT_TRUE(w.col(j).head<3>().isApprox(f[j], 1e-12));
    const Eigen::Vector3d tau = Eigen::Vector3d(2.0, 0.0, 0.0).cross(f[j]) / 4.0;
    EXPECT_LT((w.col(j).tail<3>() - tau).norm(), 1e-12);
  }
  EXPECT_THROW(contact_wrenches(c, com, 0.0), std::invalid_argument);
  EXPECT_THROW(contact_wrenches(c, com, NAN), std::invalid_argument);
  EXPECT_THROW(contact_wrenches(c, Eigen::Vector3d(NAN, 0, 0), 1.0), std::invalid_argument);
  std::vector<Contact> bad = c;
  bad[0].position.x() = INFINITY;
  EXPECT_THROW(contact_wrenches(bad, com, 1.0), std::invalid_argument);
}

TEST(GraspQuality, SixAxisContactsOnSphere) {
  for (double r : {1.0, 0.04, 3.0}) {
    expect_epsilon(sphere_contacts(axis_directions(), r), Eigen::Vector3d::Zero(), r,
                   1.0 / std::sqrt(6.0), "six axis contacts, r = " + std::to_string(r));
  }
}

TEST(GraspQuality, TwoAntipodalIsNotForceClosure) {
  expect_epsilon(sphere_contacts({Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitX()}, 1.0),
                 Eigen::Vector3d::Zero(), 1.0, 0.0, "two antipodal");
}

TEST(GraspQuality, ThreeOnTheEquator) {
  std::vector<Eigen::Vector3d> d;
  for (int k = 0; k < 3; ++k)
    d.emplace_back(std::cos(2 * kPi * k / 3), std::sin(2 * kPi * k / 3), 0);
  expect_epsilon(sphere_contacts(d, 1.0), Eigen::Vector3d::Zero(), 1.0, 0.275925,
                 "three at 120 deg");
}

TEST(GraspQuality, RegularTetrahedron) {
  const std::vector<Eigen::Vector3d> d{{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  expect_epsilon(sphere_contacts(d, 1.0), Eigen::Vector3d::Zero(), 1.0, 0.343027, "tetrahedron");
}

TEST(GraspQuality, CubeFaceCentresAtAnyScale) {
  for (double s : {1.0, 0.05}) {
    const std::vector<Contact> c = sphere_contacts(axis_directions(), s);
    expect_epsilon(c, Eigen::Vector3d::Zero(), s * std::sqrt(3.0), 0.235702,
                   "cube faces, scale " + std::to_string(s));
  }
}

// Fingertip patches on the prismatic box (a baseline grasp of Table I): the link contacts lie on
// two faces, their wrenches nearly coplanar, and the expanding polytope's horizon broke on the
// points as given. The joggled retry must give qhull's epsilon without falling back to it.
TEST(GraspQuality, PatchContactsNeedOneJoggleAndMatchQhull) {
  const Eigen::Vector3d com(2.7161922838568952e-18, -0.0070725407975729144, 0.12249999999999966);
  const double r_max = 0.12572423526644896;
  const std::vector<Contact> contacts = {
      make_contact({-0.024499999999999997, -0.021217622392718741, 4.3368086899420177e-19},
                   {0.96920242764734021, 0.24626541422315526, 0}),
      make_contact({0.00088199999999999997, 0.019689953580443002, 0.013200000000000003},
                   {-0.86602540378444082, -0.49999999999999628, -1.1564823173179368e-14}),
      make_contact({0.010972005383792517, 0.0022135516070708504, 0.026000000000000023},
                   {-0.86602540378443826, -0.50000000000000078, 0}),
      make_contact({0.010972005383792519, 0.0022135516070708504, 0.0060000000000000209},
                   {-0.86602540378443538, -0.50000000000000577, 0})};
  const QualityOptions o = l1_only();
  const auto w = contact_wrenches(contacts, com, r_max, o);
  const detail::EpaResult epa = detail::expanding_polytope_epsilon_l1(w);
  EXPECT_EQ(epa.joggles, 1);
  EXPECT_NE(epa.outcome, detail::EpaOutcome::kFailed);
  const GraspQuality fast = evaluate_grasp_quality(contacts, com, r_max, o);
  const GraspQuality ref = evaluate_grasp_quality_qhull(contacts, com, r_max, o);
  EXPECT_NEAR(fast.epsilon, ref.epsilon, 1e-8);
  EXPECT_EQ(fast.force_closure, ref.force_closure);
}

TEST(GraspQuality, ProjectEpsilonCases) {
  std::ifstream in(std::string(MEDIAL_GRASP_TEST_DATA_DIR) + "/epsilon_cases.json");
  ASSERT_TRUE(in.good());
  const nlohmann::json doc = nlohmann::json::parse(in);
  ASSERT_TRUE(doc.contains("convention"));
  const auto& cases = doc.at("cases");
  ASSERT_GE(cases.size(), 35u);
  auto vec = [](const nlohmann::json& a) {
    return Eigen::Vector3d(a.at(0).get<double>(), a.at(1).get<double>(), a.at(2).get<double>());
  };
  for (const auto& c : cases) {
    QualityOptions options = l1_only();
    options.friction = c.at("friction").get<double>();
    options.cone_edges = c.at("cone_edges").get<int>();
    std::vector<Contact> contacts;
    for (const auto& k : c.at("contacts")) {
      contacts.push_back(make_contact(vec(k.at("position")), vec(k.at("normal"))));
    }
    const Eigen::Vector3d com = vec(c.at("center_of_mass"));
    const double r_max = c.at("max_radius").get<double>();
    const double expected = c.at("epsilon_l1").get<double>();
    const std::string name = c.at("name").get<std::string>();
    EXPECT_NEAR(evaluate_grasp_quality(contacts, com, r_max, options).epsilon, expected, kTol)
        << name;
    EXPECT_NEAR(evaluate_grasp_quality_qhull(contacts, com, r_max, options).epsilon, expected, kTol)
        << name;
  }
}

TEST(GraspQuality, DegenerateSetsGiveZeroWithoutError) {
  const Eigen::Vector3d com = Eigen::Vector3d::Zero();
  for (auto eval : {&evaluate_grasp_quality, &evaluate_grasp_quality_qhull}) {
    EXPECT_EQ(eval({}, com, 1.0, {}).epsilon, 0.0);
    EXPECT_EQ(eval(sphere_contacts({Eigen::Vector3d::UnitX()}, 1.0), com, 1.0, {}).epsilon, 0.0);
    // Frictionless contacts on the equator pressing to the centre: rank 2, never force closure.
    std::vector<Eigen::Vector3d> d;
    for (int k = 0; k < 6; ++k) d.emplace_back(std::cos(kPi * k / 3), std::sin(kPi * k / 3), 0);
    QualityOptions frictionless;
    frictionless.friction = 0.0;
    const GraspQuality coplanar = eval(sphere_contacts(d, 1.0), com, 1.0, frictionless);
    EXPECT_EQ(coplanar.epsilon, 0.0);
    EXPECT_FALSE(coplanar.force_closure);
    // Same point, same normal, many times.
    std::vector<Contact> same(5, make_contact({1, 0, 0}, {-1, 0, 0}));
    EXPECT_EQ(eval(same, com, 1.0, {}).epsilon, 0.0);
  }
  std::vector<Contact> zero_normal = sphere_contacts(axis_directions(), 1.0);
  zero_normal[2].normal.setZero();
  EXPECT_THROW(evaluate_grasp_quality(zero_normal, com, 1.0), std::invalid_argument);
  EXPECT_THROW(evaluate_grasp_quality_qhull(zero_normal, com, 1.0), std::invalid_argument);
  zero_normal[2].normal = Eigen::Vector3d(NAN, 1.0, 0.0);
  EXPECT_THROW(evaluate_grasp_quality(zero_normal, com, 1.0), std::invalid_argument);
}

TEST(GraspQuality, VolumeOfTheHull) {
  const std::vector<Contact> c = sphere_contacts(axis_directions(), 1.0);
  const GraspQuality ref = evaluate_grasp_quality_qhull(c, Eigen::Vector3d::Zero(), 1.0);
  EXPECT_GT(ref.volume, 0.0);
  EXPECT_EQ(evaluate_grasp_quality(c, Eigen::Vector3d::Zero(), 1.0).volume, -1.0);
  QualityOptions with_volume;
  with_volume.compute_volume = true;
  EXPECT_NEAR(evaluate_grasp_quality(c, Eigen::Vector3d::Zero(), 1.0, with_volume).volume,
              ref.volume, 1e-12);
  // Volume scales with the 6th power of a uniform scaling of the wrenches: doubling mu's cone is
  // not uniform, but r_max -> r_max / 2 doubles the torque half only: volume x 8.
  const GraspQuality half = evaluate_grasp_quality_qhull(c, Eigen::Vector3d::Zero(), 0.5);
  EXPECT_NEAR(half.volume, 8.0 * ref.volume, 1e-9 * ref.volume);
  const std::vector<Contact> two =
      sphere_contacts({Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitX()}, 1.0);
  EXPECT_EQ(evaluate_grasp_quality_qhull(two, Eigen::Vector3d::Zero(), 1.0).volume, 0.0);
}

// Uniform random rotation.
Eigen::Matrix3d random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> g;
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  return q.normalized().toRotationMatrix();
}

std::vector<Contact> random_sphere_contacts(std::mt19937& rng, int n, double r,
                                            const Eigen::Vector3d& centre) {
  std::normal_distribution<double> g;
  std::vector<Eigen::Vector3d> d;
  for (int k = 0; k < n; ++k) d.emplace_back(g(rng), g(rng), g(rng));
  return sphere_contacts(d, r, centre);
}

TEST(GraspQuality, InvariantUnderRigidMotion) {
  // The tangent basis depends on a = (1,0,0) for |n_x| < 0.9, so a rotation about x (which keeps a
  // and n_x) maps every cone edge onto the rotated edge: epsilon is exactly invariant. Rotations
  // about other axes turn the 8-edge cones about their normals, which changes epsilon by the
  // polyhedral cone's few per cent (the remark): checked loosely.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int force_closure = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const Eigen::Vector3d com(0.01 * u(rng), 0.01 * u(rng), 0.01 * u(rng));
    std::vector<Contact> c;
    while (static_cast<int>(c.size()) < 3 + trial % 5) {
      const std::vector<Contact> k = random_sphere_contacts(rng, 1, 0.05, Eigen::Vector3d::Zero());
      if (std::abs(k[0].normal.x()) < 0.85) c.push_back(k[0]);
    }
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(kPi * u(rng), Eigen::Vector3d::UnitX()).toRotationMatrix();
    const Eigen::Vector3d t(u(rng), u(rng), u(rng));
    std::vector<Contact> moved;
    for (const auto& k : c) moved.push_back(make_contact(R * k.position + t, R * k.normal));
    const double e0 = evaluate_grasp_quality(c, com, 0.06).epsilon;
    EXPECT_NEAR(evaluate_grasp_quality(moved, R * com + t, 0.06).epsilon, e0, kTol);
    EXPECT_NEAR(evaluate_grasp_quality_qhull(moved, R * com + t, 0.06, l1_only()).epsilon, e0,
                kTol);
    const Eigen::Matrix3d Rg = random_rotation(rng);
    std::vector<Contact> turned;
    for (const auto& k : c) turned.push_back(make_contact(Rg * k.position + t, Rg * k.normal));
    const double e2 = evaluate_grasp_quality(turned, Rg * com + t, 0.06).epsilon;
    EXPECT_NEAR(e2, e0, 0.3 * std::max(e0, e2) + kTol);
    if (e0 > 0) ++force_closure;
  }
  EXPECT_GT(force_closure, 5);
}

TEST(GraspQuality, InvariantUnderTranslation) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 30; ++trial) {
    const Eigen::Vector3d com(0.01 * u(rng), 0.01 * u(rng), 0.01 * u(rng));
    std::vector<Contact> c;
    for (int k = 0; k < 4 + trial % 4; ++k) {
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      n(k % 3) = (k / 3) % 2 == 0 ? 1.0 : -1.0;
      c.push_back(make_contact(Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.05 - 0.05 * n, n));
    }
    const Eigen::Vector3d t(u(rng), u(rng), u(rng));
    std::vector<Contact> moved;
    for (const auto& k : c) moved.push_back(make_contact(k.position + t, k.normal));
    EXPECT_NEAR(evaluate_grasp_quality(c, com, 0.1).epsilon,
                evaluate_grasp_quality(moved, com + t, 0.1).epsilon, kTol);
  }
}

TEST(GraspQuality, AddingAContactNeverLowersDuplicatingKeeps) {
  std::mt19937 rng(3);
  int checked = 0;
  for (int trial = 0; trial < 60; ++trial) {
    std::vector<Contact> c =
        random_sphere_contacts(rng, 3 + trial % 4, 0.05, Eigen::Vector3d::Zero());
    const double e0 = evaluate_grasp_quality(c, Eigen::Vector3d::Zero(), 0.05).epsilon;
    std::vector<Contact> dup = c;
    dup.push_back(c[trial % c.size()]);
    EXPECT_NEAR(evaluate_grasp_quality(dup, Eigen::Vector3d::Zero(), 0.05).epsilon, e0, kTol);
    std::vector<Contact> more = c;
    const std::vector<Contact> extra =
        random_sphere_contacts(rng, 1, 0.05, Eigen::Vector3d::Zero());
    more.push_back(extra[0]);
    const double e1 = evaluate_grasp_quality(more, Eigen::Vector3d::Zero(), 0.05).epsilon;
    EXPECT_GE(e1, e0 - kTol);
    if (e0 > 0) ++checked;
  }
  EXPECT_GT(checked, 10);
}

// Support function of the L-infinity wrench set (Minkowski sum of the per-contact edge sets).
double linf_support(const Eigen::Matrix<double, 6, Eigen::Dynamic>& w, int contacts,
                    const Eigen::Matrix<double, 6, 1>& u) {
  const int m = static_cast<int>(w.cols()) / contacts;
  double h = 0.0;
  for (int c = 0; c < contacts; ++c) {
    h += std::max(0.0, (u.transpose() * w.middleCols(c * m, m)).maxCoeff());
  }
  return h;
}

TEST(GraspQuality, LinfEpsilonFastMatchesQhull) {
  QualityOptions linf;
  linf.compute_linf = true;
  EXPECT_FALSE(QualityOptions{}.compute_linf);
  std::mt19937 rng(5);
  int positive = 0;
  for (int trial = 0; trial < 6; ++trial) {
    const std::vector<Contact> c = random_sphere_contacts(rng, 3, 1.0, Eigen::Vector3d::Zero());
    const GraspQuality fast = evaluate_grasp_quality(c, Eigen::Vector3d::Zero(), 1.0, linf);
    const GraspQuality ref = evaluate_grasp_quality_qhull(c, Eigen::Vector3d::Zero(), 1.0, linf);
    EXPECT_NEAR(fast.epsilon_linf, ref.epsilon_linf, kTol * std::max(1.0, ref.epsilon_linf));
    // The L-infinity set contains the L1 set (each contact pushes with normal force in [0, 1]).
    EXPECT_GE(ref.epsilon_linf, ref.epsilon - kTol);
    if (ref.epsilon_linf > 0) ++positive;
  }
  EXPECT_GT(positive, 1);
  std::vector<Eigen::Vector3d> d;
  for (int k = 0; k < 3; ++k)
    d.emplace_back(std::cos(2 * kPi * k / 3), std::sin(2 * kPi * k / 3), 0);
  const std::vector<Contact> three = sphere_contacts(d, 1.0);
  const GraspQuality fast3 = evaluate_grasp_quality(three, Eigen::Vector3d::Zero(), 1.0, linf);
  const GraspQuality ref3 = evaluate_grasp_quality_qhull(three, Eigen::Vector3d::Zero(), 1.0, linf);
  EXPECT_GT(ref3.epsilon_linf, 0.275925);
  EXPECT_NEAR(fast3.epsilon_linf, ref3.epsilon_linf, kTol);
  // 4 and 5 contacts (no qhull reference: m^k points): epsilon_inf is a lower bound of the support
  // function in every direction, and at least the L1 epsilon.
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 4 + trial % 2;
    const std::vector<Contact> c = random_sphere_contacts(rng, n, 1.0, Eigen::Vector3d::Zero());
    const GraspQuality fast = evaluate_grasp_quality(c, Eigen::Vector3d::Zero(), 1.0, linf);
    EXPECT_EQ(evaluate_grasp_quality_qhull(c, Eigen::Vector3d::Zero(), 1.0, linf).epsilon_linf,
              -1.0);
    EXPECT_GE(fast.epsilon_linf, fast.epsilon - kTol);
    const auto w = contact_wrenches(c, Eigen::Vector3d::Zero(), 1.0, linf);
    std::normal_distribution<double> g;
    for (int k = 0; k < 2000; ++k) {
      Eigen::Matrix<double, 6, 1> u;
      for (int i = 0; i < 6; ++i) u(i) = g(rng);
      u.normalize();
      ASSERT_GE(linf_support(w, n, u), fast.epsilon_linf - 1e-9);
    }
  }
  // Six contacts: more than linf_max_contacts.
  const std::vector<Contact> six = sphere_contacts(axis_directions(), 1.0);
  EXPECT_EQ(evaluate_grasp_quality(six, Eigen::Vector3d::Zero(), 1.0, linf).epsilon_linf, -1.0);
  // Two antipodal contacts: no torque about their axis (rank 5).
  const std::vector<Contact> two =
      sphere_contacts({Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitX()}, 1.0);
  EXPECT_EQ(evaluate_grasp_quality(two, Eigen::Vector3d::Zero(), 1.0, linf).epsilon_linf, 0.0);
  EXPECT_EQ(evaluate_grasp_quality_qhull(two, Eigen::Vector3d::Zero(), 1.0, linf).epsilon_linf,
            0.0);
}

}  // namespace
}  // namespace medial_grasp
