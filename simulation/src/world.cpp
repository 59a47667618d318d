#include "deckland_sim/world.h"

#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>

#include "deckland_sim/sensors.h"

namespace deckland::sim {

namespace {
constexpr int kGroupQuad = 2, kGroupWorld = 1;
constexpr int kChildBody = 0, kChildArms = 1;  // feet: 2..5

btVector3 bt(const Eigen::Vector3d& v) {
  return {btScalar(v.x()), btScalar(v.y()), btScalar(v.z())};
}
Eigen::Vector3d eig(const btVector3& v) { return {v.x(), v.y(), v.z()}; }
btTransform bt(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  return btTransform(
      btQuaternion(btScalar(q.x()), btScalar(q.y()), btScalar(q.z()), btScalar(q.w())),
      bt(Eigen::Vector3d(T.translation())));
}
}  // namespace

struct World::Bullet {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  // Creation order: sea, deck, quad (destroyed in reverse by ~World).
  btStaticPlaneShape sea_shape{btVector3(0, 0, 1), 0};
  std::unique_ptr<btRigidBody> sea;
  btCompoundShape deck_shape;
  std::unique_ptr<btBoxShape> deck_box;
  btDefaultMotionState deck_motion;
  std::unique_ptr<btRigidBody> deck;
  btCompoundShape quad_shape;
  std::unique_ptr<btBoxShape> body_box, arms_box;
  std::unique_ptr<btSphereShape> foot;
  btDefaultMotionState quad_motion;
  std::unique_ptr<btRigidBody> quad;
};

World::World(const Scenario& scenario, const SeaMotion& sea, const Eigen::Vector2d& pad_half)
    : sc_(scenario),
      sea_(sea),
      pad_half_(pad_half),
      dt_(1.0 / scenario.physics_rate_hz),
      b_(std::make_unique<Bullet>()),
      autopilot_(scenario.quad, QuadGeometry::inertia()),
      airframe_(drawAirframe(scenario.quad, scenario.seed)),
      rng_(scenario.seed ^ 0xB0117E7ULL) {
  Bullet& b = *b_;
  b.world.setGravity(btVector3(0, 0, -9.81));
  {
    btRigidBody::btRigidBodyConstructionInfo ci(0, nullptr, &b.sea_shape);
    ci.m_friction = 0.8;
    b.sea = std::make_unique<btRigidBody>(ci);
    b.world.addRigidBody(b.sea.get(), kGroupWorld, kGroupQuad | kGroupWorld);
  }
  {
    const Eigen::Vector2d L = sc_.vessel.deck_size_m;
    b.deck_box = std::make_unique<btBoxShape>(btVector3(L.x() / 2, L.y() / 2, 0.1));
    btTransform child;
    child.setIdentity();
    child.setOrigin(btVector3(0, 0, -0.1));  // top face = pad surface (deck frame z = 0)
    b.deck_shape.addChildShape(child, b.deck_box.get());
    b.deck_motion.setWorldTransform(bt(sea_.at(0).wMd));
    btRigidBody::btRigidBodyConstructionInfo ci(0, &b.deck_motion, &b.deck_shape);
    ci.m_friction = 1.0;
    b.deck = std::make_unique<btRigidBody>(ci);
    b.deck->setCollisionFlags(b.deck->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
    b.deck->setActivationState(DISABLE_DEACTIVATION);
    b.world.addRigidBody(b.deck.get(), kGroupWorld, kGroupQuad | kGroupWorld);
  }
  {
    using G = QuadGeometry;
    btTransform c;
    c.setIdentity();
    b.body_box = std::make_unique<btBoxShape>(btVector3(0.12, 0.12, 0.04));
    b.quad_shape.addChildShape(c, b.body_box.get());
    b.arms_box =
        std::make_unique<btBoxShape>(btVector3(G::kArmHalfSpan_m, G::kArmHalfSpan_m, 0.01));
    c.setOrigin(btVector3(0, 0, 0.03));
    b.quad_shape.addChildShape(c, b.arms_box.get());
    b.foot = std::make_unique<btSphereShape>(G::kFootRadius_m);
    for (int i = 0; i < 4; ++i) {
      const double sx = (i & 1) ? 1 : -1, sy = (i & 2) ? 1 : -1;
      c.setOrigin(btVector3(sx * G::kGearHalfSpan_m, sy * G::kGearHalfSpan_m,
                            -G::kGearDepth_m + G::kFootRadius_m));
      b.quad_shape.addChildShape(c, b.foot.get());
    }
    Eigen::Isometry3d wMb = Eigen::Isometry3d::Identity();
    wMb.linear() = Eigen::AngleAxisd(sc_.quad.start_yaw_deg * M_PI / 180, Eigen::Vector3d::UnitZ())
                       .toRotationMatrix();
    wMb.translation() = sc_.quad.start + Eigen::Vector3d(0, 0, G::kGearDepth_m);
    b.quad_motion.setWorldTransform(bt(wMb));
    btRigidBody::btRigidBodyConstructionInfo ci(airframe_.mass_kg, &b.quad_motion, &b.quad_shape,
                                                bt(G::inertia()));
    ci.m_friction = 1.0;
    ci.m_restitution = 0.0;
    b.quad = std::make_unique<btRigidBody>(ci);
    b.quad->setActivationState(DISABLE_DEACTIVATION);
    b.world.addRigidBody(b.quad.get(), kGroupQuad, kGroupWorld);
  }
  wind_ = Eigen::Vector3d(sc_.faults.wind_mps.x(), sc_.faults.wind_mps.y(), 0);
  if (sc_.turbulence.model == "dryden") {
    turbulence_ = std::make_unique<DrydenTurbulence>(
        sc_.turbulence.wind_20ft_mps, sc_.faults.wind_mps, sc_.turbulence.min_airspeed_mps,
        streamSeed(sc_.seed, kTurbulenceStream));
  }
  deck_now_ = sea_.at(0);
  autopilot_.arm();
}

World::~World() {
  Bullet& b = *b_;
  b.world.removeRigidBody(b.quad.get());
  b.quad.reset();
  b.world.removeRigidBody(b.deck.get());
  b.deck.reset();
  b.world.removeRigidBody(b.sea.get());
  b.sea.reset();
}

WorldTruth World::truth() const {
  WorldTruth w;
  w.t_s = t_;
  const btTransform& T = b_->quad->getCenterOfMassTransform();
  const btQuaternion q = T.getRotation();
  w.quad.q_wb = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).normalized();
  w.quad.position_w = eig(T.getOrigin());
  w.quad.velocity_w = eig(b_->quad->getLinearVelocity());
  w.quad.omega_b = w.quad.q_wb.conjugate() * eig(b_->quad->getAngularVelocity());
  w.deck = deck_now_;
  return w;
}

void World::step(const Setpoint& sp) { step(sp, truth().quad); }

void World::step(const Setpoint& sp, const QuadState& estimate) {
  Bullet& b = *b_;
  const WorldTruth x = truth();
  pre_step_ = x;
  const Wrench u = autopilot_.step(sp, estimate, dt_);
  // Wind gusts: Ornstein-Uhlenbeck around the steady wind, correlation time 2 s.
  if (sc_.faults.gust_mps > 0) {
    std::normal_distribution<double> n01(0.0, 1.0);
    const double tau = 2.0, k = std::sqrt(2 * dt_ / tau) * sc_.faults.gust_mps;
    for (int i = 0; i < 3; ++i)
      gust_[i] += -gust_[i] * dt_ / tau + k * (i == 2 ? 0.3 : 1.0) * n01(rng_);
  }
  wind_ = Eigen::Vector3d(sc_.faults.wind_mps.x(), sc_.faults.wind_mps.y(), 0) + gust_;
  // Dryden turbulence at the quad's height above the sea (z = 0), carried past it by the mean
  // wind (turbulence.h).
  if (turbulence_) wind_ += turbulence_->step(dt_, x.quad.position_w.z(), x.quad.velocity_w);
  const Eigen::Vector3d drag = -airframe_.drag_coeff * (x.quad.velocity_w - wind_);
  // The commanded thrust as the real airframe gives it: its own propellers, its battery now, and
  // ground effect over the surface under the rotors (the deck where it is under them, else the
  // sea).
  double thrust_n = u.thrust_n * airframe_.thrust_scale * batteryThrustFactor(sc_.quad, t_);
  if (sc_.quad.rotor_radius_m > 0) {
    const Eigen::Vector3d p_d = x.deck.wMd.inverse() * x.quad.position_w;
    const bool over_deck = std::abs(p_d.x()) <= 0.5 * sc_.vessel.deck_size_m.x() &&
                           std::abs(p_d.y()) <= 0.5 * sc_.vessel.deck_size_m.y() && p_d.z() > 0;
    thrust_n *=
        groundEffectFactor(over_deck ? p_d.z() : x.quad.position_w.z(), sc_.quad.rotor_radius_m);
  }
  const Eigen::Vector3d thrust_w = x.quad.q_wb * Eigen::Vector3d(0, 0, thrust_n);
  b.quad->applyCentralForce(bt(Eigen::Vector3d(thrust_w + drag)));
  b.quad->applyTorque(bt(Eigen::Vector3d(x.quad.q_wb * u.torque_b)));
  // The deck moves to its pose at the end of the step; Bullet derives its velocity from it.
  const DeckState deck_next = sea_.at(t_ + dt_);
  b.deck_motion.setWorldTransform(bt(deck_next.wMd));
  b.world.stepSimulation(dt_, 0, dt_);
  t_ += dt_;
  deck_now_ = deck_next;
  if (x.quad.position_w.z() > sc_.quad.start.z() + QuadGeometry::kGearDepth_m + 0.3)
    lifted_off_ = true;
  processContacts();
}

void World::processContacts() {
  Bullet& b = *b_;
  const WorldTruth x = truth();
  const Eigen::Matrix3d R = x.quad.q_wb.toRotationMatrix();
  const double tilt_deg = std::acos(std::clamp(R(2, 2), -1.0, 1.0)) * 180 / M_PI;
  bool on_deck = false, on_ground = false;
  auto problem = [&]() {
    if (report_.first_problem_time_s < 0) report_.first_problem_time_s = t_;
  };
  const int n = b.dispatcher.getNumManifolds();
  for (int i = 0; i < n; ++i) {
    btPersistentManifold* m = b.dispatcher.getManifoldByIndexInternal(i);
    const btCollisionObject* o0 = m->getBody0();
    const btCollisionObject* o1 = m->getBody1();
    const bool quad_is_0 = o0 == b.quad.get();
    if (!quad_is_0 && o1 != b.quad.get()) continue;
    const btCollisionObject* other = quad_is_0 ? o1 : o0;
    for (int k = 0; k < m->getNumContacts(); ++k) {
      const btManifoldPoint& p = m->getContactPoint(k);
      if (p.getDistance() > 0.005) continue;
      const int child = quad_is_0 ? p.m_index0 : p.m_index1;
      const Eigen::Vector3d pw = eig(quad_is_0 ? p.getPositionWorldOnA() : p.getPositionWorldOnB());
      const bool foot = child != kChildBody && child != kChildArms;
      if (other == b.sea.get()) {
        on_ground = true;
        if (lifted_off_ && !report_.hit_sea) {
          report_.hit_sea = true;
          problem();
        }
        continue;
      }
      if (other != b.deck.get()) continue;
      on_deck = on_deck || foot;
      const Eigen::Isometry3d dMw = x.deck.wMd.inverse();
      const Eigen::Vector3d p_d = dMw * pw;
      if (!report_.touched_deck) {
        report_.touched_deck = true;
        report_.touchdown_time_s = t_;
        // The solver has already damped this step's velocity: take the quad's before the step.
        const QuadTruth& q0 = pre_step_.quad;
        const Eigen::Vector3d vq = q0.velocity_w + (q0.q_wb * q0.omega_b).cross(pw - q0.position_w);
        const Eigen::Vector3d vd =
            x.deck.velocity_w + x.deck.angular_velocity_w.cross(pw - x.deck.wMd.translation());
        report_.touchdown_rel_vz_mps = (vq - vd).z();
        report_.touchdown_error_m = (dMw * x.quad.position_w).head<2>().norm();
        report_.touchdown_deck_tilt_deg =
            std::acos(std::clamp(x.deck.wMd.linear()(2, 2), -1.0, 1.0)) * 180 / M_PI;
        report_.motors_cut_at_touchdown = autopilot_.motorsCut();
      }
      if (std::abs(p_d.x()) > pad_half_.x() || std::abs(p_d.y()) > pad_half_.y()) {
        if (!report_.touchdown_off_pad) {
          report_.touchdown_off_pad = true;
          problem();
        }
      }
      if (!foot && !report_.hard_contact) {
        report_.hard_contact = true;
        problem();
      }
      if (tilt_deg > 45 && !report_.tipped) {
        report_.tipped = true;
        problem();
      }
    }
  }
  report_.on_deck_now = on_deck;
  report_.on_ground_now = on_ground;
}

void World::placeQuad(const Eigen::Isometry3d& wMb, const Eigen::Vector3d& v) {
  b_->quad->setWorldTransform(bt(wMb));
  b_->quad_motion.setWorldTransform(bt(wMb));
  b_->quad->setLinearVelocity(bt(v));
  b_->quad->setAngularVelocity(btVector3(0, 0, 0));
  if (wMb.translation().z() > sc_.quad.start.z() + QuadGeometry::kGearDepth_m + 0.3)
    lifted_off_ = true;
}

RayHit World::rayHit(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const {
  btCollisionWorld::ClosestRayResultCallback cb(bt(from), bt(to));
  cb.m_collisionFilterGroup = kGroupWorld;
  cb.m_collisionFilterMask = kGroupWorld;
  b_->world.rayTest(bt(from), bt(to), cb);
  RayHit hit;
  if (!cb.hasHit()) return hit;
  hit.distance_m = cb.m_closestHitFraction * (to - from).norm();
  const btVector3& n = cb.m_hitNormalWorld;
  hit.normal_w = Eigen::Vector3d(n.x(), n.y(), n.z()).normalized();
  return hit;
}

}  // namespace deckland::sim
