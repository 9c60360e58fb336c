// The physical world on ODE, set up and stepped as rcssserver3d 0.7.3 does (spec sections 1, 3, 4, 5):
// drag before the step, collision, one dWorldStep of 20 ms, sensors after. PhysicsMode::Fast builds each
// robot with fewer bodies and rows (build_reduced, fast_joint_groups.hpp) and steps the same way.
//
// Collision is done pair by pair instead of through an ODE space: the scene is a handful of known kinds
// (ground plane, a few static boxes, one ball, robots whose own parts never collide), so testing robot
// bounding boxes against each other and their parts against the plane is cheaper than any space, and
// keeps the step free of allocation.
#include "sim/world.hpp"

#include <ode/ode.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "sim/contact_surface_mix.hpp"
#include "sim/fast_joint_groups.hpp"
#include "sim/feedback_pool.hpp"
#include "sim/field_obstacles.hpp"
#include "sim/ode_runtime.hpp"

namespace kicklab::sim {
namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

Vec3 to_vec(const dReal* v) { return {v[0], v[1], v[2]}; }

Mat3 to_mat(const dReal* r) {  // dMatrix3 is 3x4 row-major
  Mat3 m;
  m << r[0], r[1], r[2], r[4], r[5], r[6], r[8], r[9], r[10];
  return m;
}

void to_ode(const Mat3& m, dMatrix3 r) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r[i * 4 + j] = m(i, j);
    r[i * 4 + 3] = 0.0;
  }
}

Mat3 yaw_rotation(double yaw) { return Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix(); }

struct Aabb {
  double v[6] = {0, 0, 0, 0, 0, 0};  // minx maxx miny maxy minz maxz, as ODE
  bool overlaps(const Aabb& o) const {
    return v[0] <= o.v[1] && o.v[0] <= v[1] && v[2] <= o.v[3] && o.v[2] <= v[3] && v[4] <= o.v[5] &&
           o.v[4] <= v[5];
  }
  void grow(const Aabb& o) {
    for (int i = 0; i < 6; i += 2) {
      v[i] = std::min(v[i], o.v[i]);
      v[i + 1] = std::max(v[i + 1], o.v[i + 1]);
    }
  }
};

Aabb geom_aabb(dGeomID g) {
  Aabb a;
  dGeomGetAABB(g, a.v);
  return a;
}

bool body_awake(dBodyID b) { return b != nullptr && dBodyIsEnabled(b) != 0; }

void set_mass(dBodyID body, const robot::Shape& shape, double mass) {
  dMass m;
  switch (shape.kind) {
    case robot::ShapeKind::Box:
      dMassSetBoxTotal(&m, mass, shape.box_size.x(), shape.box_size.y(), shape.box_size.z());
      break;
    case robot::ShapeKind::Sphere:
      dMassSetSphereTotal(&m, mass, shape.radius);
      break;
    case robot::ShapeKind::Capsule:
      dMassSetCapsuleTotal(&m, mass, 3, shape.radius, shape.length);  // axis z, as ODE's capsule geom
      break;
  }
  dBodySetMass(body, &m);
}

dGeomID make_geom(const robot::Shape& shape) {
  switch (shape.kind) {
    case robot::ShapeKind::Box:
      return dCreateBox(nullptr, shape.box_size.x(), shape.box_size.y(), shape.box_size.z());
    case robot::ShapeKind::Sphere:
      return dCreateSphere(nullptr, shape.radius);
    case robot::ShapeKind::Capsule:
      return dCreateCapsule(nullptr, shape.radius, shape.length);
  }
  return nullptr;
}

// The four pair kinds a robot part can be in, for events and precomputed surfaces.
enum class PairKind { RobotGround, RobotObstacle, RobotBall, RobotRobot, BallGround, BallObstacle };

}  // namespace

struct World::Impl {
  struct Collider {
    dGeomID geom = nullptr;
    dBodyID body_id = nullptr;
    std::size_t body = 0;
    int sensor = -1;  // force sensor index of this body, or -1
    Aabb aabb;
  };

  // Fast mode: hinges merged into one ODE joint (ball or universal) plus a user-mode angular motor whose
  // axes are the dual basis of the hinge axes (see fast_joint_groups.hpp), set before every step.
  struct JointGroup {
    JointGroupPlan plan;
    std::vector<Vec3> axes;  // hinge axes, robot frame, parent end first
    dJointID constraint = nullptr;
    dJointID motor = nullptr;
    dBodyID parent = nullptr, child = nullptr;
    double angle[3] = {0, 0, 0};  // hinge angles as of the last update_angles()
    double vel[3] = {0, 0, 0};    // commanded hinge velocities (rad/s)
    // Integration drift: ODE integrates the two end bodies' rotations separately, so even at exactly the
    // solved rates the relative rotation picks up a second-order term (w_parent x w_rel dt^2 / 2) that can
    // lie along another hinge of the group (a hinge chain puts it across its own axis, where the hinge rows
    // correct it). Measured after each step against the solved rates and subtracted from the next step's
    // motor targets, it keeps an undriven hinge of the group where it is (raj3 drifted 1.1 deg in
    // joints.txt).
    Vec3 dual[3] = {Vec3::Zero(), Vec3::Zero(),
                    Vec3::Zero()};  // the dual basis used in the last step's motor rows
    double start[3] = {0, 0, 0};    // hinge angles at the start of the last step
    double drift[3] = {0, 0, 0};    // rad per step
    // Torque bounds (see fast_step): a motor row whose torque stays inside its bound solves the same
    // without it, and ODE's LCP is much cheaper for unbounded rows.
    bool unbounded[3] = {false, false, false};                        // this step's row has FMax = infinity
    double torque[3] = {0, 0, 0};                                     // hinge torque of the last step (N m)
    Vec3 world_axis[3] = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};  // hinge axes at the step's start
    dJointFeedback feedback{};
  };

  struct Robot {
    RobotId id = 0;
    robot::RobotModel model;
    std::vector<dBodyID> bodies;      // per model body: the ODE body carrying it (Fast: lumped ones share)
    std::vector<dBodyID> ode_bodies;  // each ODE body once, creation order (Exact: == bodies)
    std::vector<double> drag_scale;   // per ode_bodies entry: how many model bodies it carries
    std::vector<Vec3> frame_offset;   // per model body: its centre in its ODE body's frame (Exact: 0)
    std::vector<int> lumped_group, lumped_slot;  // per model body: group and chain position, or -1
    std::vector<dJointID> joints;                // per model joint: its hinge, or nullptr when in a group
    std::vector<int> joint_group, joint_slot;    // per model joint: group index and slot, or -1
    std::vector<JointGroup> groups;
    double cycle = 0.02;           // the step length, for the groups' drift correction
    bool unbounded_motors = true;  // PhysicsSpec::fast_unbounded_motors
    std::vector<Collider> colliders;
    Aabb aabb;           // union of the colliders', refreshed each collision pass
    bool awake = false;  // any body enabled, refreshed each collision pass
    RobotSensors sensors;
    // Accelerometer state (see step()): the torso velocity of the previous sample.
    Vec3 acc_last_velocity = Vec3::Zero();
    bool acc_primed = false;
    bool acc_override = false;  // a beam after the sample: the next sample still sees these
    Vec3 acc_override_velocity = Vec3::Zero();
    Mat3 acc_override_rotation = Mat3::Identity();
    // Force sensor accumulation over the contacts of one step (world frame).
    std::vector<Vec3> force_sum, centre_sum;
    std::vector<double> force_weight;
    std::vector<int> contact_count;
    // Asleep robot (see collide_all): per force sensor, whether its geom touches the ground or a static
    // box this pass, and the last reading that came from contact joint feedback, which FRP repeats.
    std::vector<bool> asleep_touch;
    std::vector<ForceReading> last_fed;
  };

  struct SensorContact {
    Robot* robot = nullptr;
    int sensor = -1;
    bool first = true;  // the sensor's body is body1 of the contact joint (its force is f1)
    dJointFeedback* feedback = nullptr;
    Vec3 position = Vec3::Zero();
  };

  SimSpec spec;
  std::uint64_t seed = 0;
  dWorldID world = nullptr;
  // ODE's default stepping "threading" is one process-wide job list: two worlds stepping in two threads
  // corrupt it (assertion in ReleaseAJob, seen in WorldsInParallelThreads). Each world gets its own.
  dThreadingImplementationID threading = nullptr;
  dJointGroupID contact_group = nullptr;
  dGeomID ground = nullptr;
  std::vector<dGeomID> obstacles;
  std::vector<Aabb> obstacle_aabbs;
  dBodyID ball_body = nullptr;
  dGeomID ball_geom = nullptr;
  std::vector<std::unique_ptr<Robot>> robots;  // in creation order
  RobotId next_id = 0;
  double time = 0.0;
  double ode_seconds = 0.0;
  std::vector<ContactEvent> events;
  std::vector<dContact> contact_buffer;
  std::vector<SensorContact> sensor_contacts;
  FeedbackPool feedback;
  dSurfaceParameters surfaces[6]{};

  explicit Impl(SimSpec s, std::uint64_t sd) : spec(std::move(s)), seed(sd) {
    ensure_ode_for_this_thread();
    const PhysicsSpec& ph = spec.physics;
    world = dWorldCreate();
    threading = dThreadingAllocateSelfThreadedImplementation();
    dWorldSetStepThreadingImplementation(world, dThreadingImplementationGetFunctions(threading), threading);
    dWorldSetGravity(world, ph.gravity.x(), ph.gravity.y(), ph.gravity.z());
    dWorldSetCFM(world, ph.world_cfm);
    dWorldSetERP(world, ph.world_erp);
    dWorldSetContactSurfaceLayer(world, ph.contact_surface_layer);
    dWorldSetAutoDisableFlag(world, ph.auto_disable ? 1 : 0);
    contact_group = dJointGroupCreate(0);
    contact_buffer.resize(static_cast<std::size_t>(std::max(1, ph.max_contacts)));

    surfaces[static_cast<int>(PairKind::RobotGround)] = mix_surfaces(spec.robot_surface, spec.field.ground);
    surfaces[static_cast<int>(PairKind::RobotObstacle)] =
        mix_surfaces(spec.robot_surface, spec.field.obstacles);
    surfaces[static_cast<int>(PairKind::RobotBall)] = mix_surfaces(spec.robot_surface, spec.ball.surface);
    surfaces[static_cast<int>(PairKind::RobotRobot)] = mix_surfaces(spec.robot_surface, spec.robot_surface);
    surfaces[static_cast<int>(PairKind::BallGround)] = mix_surfaces(spec.ball.surface, spec.field.ground);
    surfaces[static_cast<int>(PairKind::BallObstacle)] =
        mix_surfaces(spec.ball.surface, spec.field.obstacles);

    ground = dCreatePlane(nullptr, 0, 0, 1, 0);
    for (const ObstacleBox& b : field_obstacle_boxes(spec.field)) {
      dGeomID g = dCreateBox(nullptr, b.size.x(), b.size.y(), b.size.z());
      dGeomSetPosition(g, b.centre.x(), b.centre.y(), b.centre.z());
      obstacles.push_back(g);
      obstacle_aabbs.push_back(geom_aabb(g));
    }

    ball_body = dBodyCreate(world);
    dMass m;
    dMassSetSphereTotal(&m, spec.ball.mass, spec.ball.radius);
    dBodySetMass(ball_body, &m);
    dBodySetPosition(ball_body, 0.0, 0.0, spec.ball.radius);
    ball_geom = dCreateSphere(nullptr, spec.ball.radius);
    dGeomSetBody(ball_geom, ball_body);
  }

  ~Impl() {
    dJointGroupEmpty(contact_group);
    for (auto& r : robots) destroy_robot_bodies(*r);
    dGeomDestroy(ball_geom);
    for (dGeomID g : obstacles) dGeomDestroy(g);
    dGeomDestroy(ground);
    dJointGroupDestroy(contact_group);
    dWorldSetStepThreadingImplementation(world, nullptr, nullptr);
    dWorldDestroy(world);
    dThreadingFreeImplementation(threading);
  }

  static void destroy_robot_bodies(Robot& r) {
    for (Collider& c : r.colliders) dGeomDestroy(c.geom);
    for (dJointID j : r.joints)
      if (j != nullptr) dJointDestroy(j);
    for (JointGroup& g : r.groups) {
      dJointDestroy(g.motor);
      dJointDestroy(g.constraint);
    }
    for (dBodyID b : r.ode_bodies) dBodyDestroy(b);
    r.colliders.clear();
    r.joints.clear();
    r.groups.clear();
    r.bodies.clear();
    r.ode_bodies.clear();
  }

  Robot& robot(RobotId id) {
    for (auto& r : robots)
      if (r->id == id) return *r;
    throw std::out_of_range("sim::World: no robot with id " + std::to_string(id));
  }
  const Robot& robot(RobotId id) const { return const_cast<Impl*>(this)->robot(id); }

  RobotId add_robot(const robot::RobotModel& model, const Vec3& torso_position, double yaw) {
    ensure_ode_for_this_thread();
    auto r = std::make_unique<Robot>();
    r->id = next_id++;
    r->model = model;
    if (spec.physics.mode == PhysicsMode::Fast) {
      r->cycle = spec.physics.cycle;
      r->unbounded_motors = spec.physics.fast_unbounded_motors;
      build_reduced(*r, torso_position, yaw);
      finish_robot(*r);
      robots.push_back(std::move(r));
      return robots.back()->id;
    }
    const Mat3 rot = yaw_rotation(yaw);
    dMatrix3 R;
    to_ode(rot, R);
    std::vector<int> body_sensor(model.bodies.size(), -1);
    for (std::size_t s = 0; s < model.force_sensors.size(); ++s)
      body_sensor.at(model.force_sensors[s].body) = static_cast<int>(s);
    for (std::size_t i = 0; i < model.bodies.size(); ++i) {
      const robot::BodySpec& bs = model.bodies[i];
      dBodyID b = dBodyCreate(world);
      const Vec3 p = torso_position + rot * bs.position;
      dBodySetPosition(b, p.x(), p.y(), p.z());
      dBodySetRotation(b, R);
      set_mass(b, bs.shape, bs.mass);
      r->bodies.push_back(b);
      if (bs.has_collider) {
        Collider c;
        c.geom = make_geom(bs.shape);
        dGeomSetBody(c.geom, b);
        c.body_id = b;
        c.body = i;
        c.sensor = body_sensor[i];
        r->colliders.push_back(c);
      }
    }
    const robot::HingeParams& hp = model.hinge;
    for (const robot::JointSpec& js : model.joints) {
      dJointID j = dJointCreateHinge(world, nullptr);
      dJointAttach(j, r->bodies.at(js.child), r->bodies.at(js.parent));  // body1 = child, as the RSG files
      const Vec3 a = torso_position + rot * js.anchor;
      const Vec3 ax = rot * js.axis;
      dJointSetHingeAnchor(j, a.x(), a.y(), a.z());
      dJointSetHingeAxis(j, ax.x(), ax.y(), ax.z());
      dJointSetHingeParam(j, dParamLoStop, js.min_angle);
      dJointSetHingeParam(j, dParamHiStop, js.max_angle);
      dJointSetHingeParam(j, dParamFMax, js.max_force);
      dJointSetHingeParam(j, dParamVel, 0.0);
      dJointSetHingeParam(j, dParamCFM, hp.cfm);
      dJointSetHingeParam(j, dParamStopCFM, hp.stop_cfm);
      dJointSetHingeParam(j, dParamStopERP, hp.stop_erp);
      dJointSetHingeParam(j, dParamFudgeFactor, hp.fudge_factor);
      dJointSetHingeParam(j, dParamBounce, hp.bounce);
      r->joints.push_back(j);
    }
    r->ode_bodies = r->bodies;
    finish_robot(*r);
    robots.push_back(std::move(r));
    return robots.back()->id;
  }

  // Per-robot bookkeeping common to both modes.
  static void finish_robot(Robot& rr) {
    Robot* r = &rr;
    const robot::RobotModel& model = r->model;
    const std::size_t nb = model.bodies.size(), nj = model.joints.size();
    if (r->drag_scale.empty()) r->drag_scale.assign(r->ode_bodies.size(), 1.0);
    if (r->frame_offset.empty()) r->frame_offset.assign(nb, Vec3::Zero());
    if (r->lumped_group.empty()) r->lumped_group.assign(nb, -1);
    if (r->lumped_slot.empty()) r->lumped_slot.assign(nb, -1);
    if (r->joint_group.empty()) r->joint_group.assign(nj, -1);
    if (r->joint_slot.empty()) r->joint_slot.assign(nj, -1);
    const std::size_t ns = model.force_sensors.size();
    r->sensors.joint_angles.assign(model.joints.size(), 0.0);
    r->sensors.forces.assign(ns, ForceReading{});
    r->force_sum.assign(ns, Vec3::Zero());
    r->centre_sum.assign(ns, Vec3::Zero());
    r->force_weight.assign(ns, 0.0);
    r->contact_count.assign(ns, 0);
    r->asleep_touch.assign(ns, false);
    r->last_fed.assign(ns, ForceReading{});
  }

  // Fast mode's robot: hinge groups merged (fast_joint_groups.hpp), their mass-only spheres lumped into the
  // group's child. A body whose mass centre moves keeps its model frame through frame_offset and offset
  // geoms, so poses, FRP and collisions see the same shapes in the same places.
  void build_reduced(Robot& r, const Vec3& torso_position, double yaw) {
    const robot::RobotModel& model = r.model;
    const std::size_t nb = model.bodies.size(), nj = model.joints.size();
    const Mat3 rot = yaw_rotation(yaw);
    dMatrix3 R;
    to_ode(rot, R);
    std::vector<JointGroupPlan> plans = plan_joint_groups(model);
    // Every other hinge becomes a group of one: a hinge without motor or stops plus a one-axis angular
    // motor carrying them (the same rows as ODE's powered hinge), so that its bound can go too (fast_step).
    std::vector<bool> merged(nj, false);
    for (const JointGroupPlan& p : plans)
      for (std::size_t ji : p.joints) merged[ji] = true;
    for (std::size_t ji = 0; ji < nj; ++ji)
      if (!merged[ji]) plans.push_back({{ji}, model.joints[ji].parent, model.joints[ji].child, {}});
    r.bodies.assign(nb, nullptr);
    r.frame_offset.assign(nb, Vec3::Zero());
    r.lumped_group.assign(nb, -1);
    r.lumped_slot.assign(nb, -1);
    r.joint_group.assign(nj, -1);
    r.joint_slot.assign(nj, -1);
    std::vector<std::vector<std::size_t>> carried(nb);  // lumped bodies carried by each group child
    for (std::size_t g = 0; g < plans.size(); ++g) {
      for (std::size_t i = 0; i < plans[g].lumped.size(); ++i) {
        r.lumped_group[plans[g].lumped[i]] = static_cast<int>(g);
        r.lumped_slot[plans[g].lumped[i]] = static_cast<int>(i);
        carried[plans[g].child].push_back(plans[g].lumped[i]);
      }
      for (std::size_t i = 0; i < plans[g].joints.size(); ++i) {
        r.joint_group[plans[g].joints[i]] = static_cast<int>(g);
        r.joint_slot[plans[g].joints[i]] = static_cast<int>(i);
      }
    }
    std::vector<int> body_sensor(nb, -1);
    for (std::size_t s = 0; s < model.force_sensors.size(); ++s)
      body_sensor.at(model.force_sensors[s].body) = static_cast<int>(s);
    for (std::size_t i = 0; i < nb; ++i) {
      if (r.lumped_group[i] >= 0) continue;
      const robot::BodySpec& bs = model.bodies[i];
      dMass m;
      dBodyID b = dBodyCreate(world);
      set_mass(b, bs.shape, bs.mass);
      dBodyGetMass(b, &m);
      for (std::size_t l : carried[i]) {
        const robot::BodySpec& ls = model.bodies[l];
        dMass ml;
        dMassSetSphereTotal(&ml, ls.mass, ls.shape.radius);
        const Vec3 d = ls.position - bs.position;
        dMassTranslate(&ml, d.x(), d.y(), d.z());
        dMassAdd(&m, &ml);
      }
      const Vec3 com(m.c[0], m.c[1], m.c[2]);  // relative to the model centre, robot frame
      dMassTranslate(&m, -com.x(), -com.y(), -com.z());
      dBodySetMass(b, &m);
      const Vec3 p = torso_position + rot * (bs.position + com);
      dBodySetPosition(b, p.x(), p.y(), p.z());
      dBodySetRotation(b, R);
      r.bodies[i] = b;
      r.frame_offset[i] = -com;
      r.ode_bodies.push_back(b);
      r.drag_scale.push_back(1.0 + static_cast<double>(carried[i].size()));
      for (std::size_t l : carried[i]) {
        r.bodies[l] = b;
        r.frame_offset[l] = model.bodies[l].position - bs.position - com;
      }
      if (bs.has_collider) {
        Collider c;
        c.geom = make_geom(bs.shape);
        dGeomSetBody(c.geom, b);
        if (com.squaredNorm() > 0.0) dGeomSetOffsetPosition(c.geom, -com.x(), -com.y(), -com.z());
        c.body_id = b;
        c.body = i;
        c.sensor = body_sensor[i];
        r.colliders.push_back(c);
      }
    }
    const robot::HingeParams& hp = model.hinge;
    r.joints.assign(nj, nullptr);  // no motor hinges: every joint is in a group
    for (const JointGroupPlan& plan : plans) {
      JointGroup g;
      g.plan = plan;
      for (std::size_t ji : plan.joints) g.axes.push_back(model.joints[ji].axis);
      g.parent = r.bodies[plan.parent];
      g.child = r.bodies[plan.child];
      const Vec3 a = torso_position + rot * model.joints[plan.joints[0]].anchor;
      const int k = static_cast<int>(plan.joints.size());
      if (k == 1) {
        g.constraint = dJointCreateHinge(world, nullptr);
        dJointAttach(g.constraint, g.child, g.parent);  // body1 = child, as the RSG files
        const Vec3 ax = rot * g.axes[0];
        dJointSetHingeAnchor(g.constraint, a.x(), a.y(), a.z());
        dJointSetHingeAxis(g.constraint, ax.x(), ax.y(), ax.z());
      } else if (k == 3) {
        g.constraint = dJointCreateBall(world, nullptr);
        dJointAttach(g.constraint, g.child, g.parent);
        dJointSetBallAnchor(g.constraint, a.x(), a.y(), a.z());
      } else {  // universal: axis 1 fixed in body 1 (the parent), axis 2 in body 2 (the child)
        g.constraint = dJointCreateUniversal(world, nullptr);
        dJointAttach(g.constraint, g.parent, g.child);
        const Vec3 a1 = rot * g.axes[0], a2 = rot * g.axes[1];
        dJointSetUniversalAnchor(g.constraint, a.x(), a.y(), a.z());
        // Each axis setter measures the new axis against the other one (default x, y): go through an
        // intermediate axis 1 so that no step sees two parallel axes.
        const Vec3 via = std::abs(a2.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitZ();
        dJointSetUniversalAxis1(g.constraint, via.x(), via.y(), via.z());
        dJointSetUniversalAxis2(g.constraint, a2.x(), a2.y(), a2.z());
        dJointSetUniversalAxis1(g.constraint, a1.x(), a1.y(), a1.z());
      }
      g.motor = dJointCreateAMotor(world, nullptr);
      dJointAttach(g.motor, g.child, g.parent);  // body 1 = child, as the hinges
      dJointSetAMotorMode(g.motor, dAMotorUser);
      dJointSetAMotorNumAxes(g.motor, k);
      for (int i = 0; i < k; ++i) {
        const int o = dParamGroup * i;
        dJointSetAMotorParam(g.motor, dParamStopERP + o, hp.stop_erp);
        dJointSetAMotorParam(g.motor, dParamFudgeFactor + o, hp.fudge_factor);
        dJointSetAMotorParam(g.motor, dParamBounce + o, hp.bounce);
      }
      r.groups.push_back(std::move(g));
    }
    for (JointGroup& g : r.groups) {
      dJointSetFeedback(g.motor, &g.feedback);  // the groups no longer move in memory
      update_angles(g);
      update_group_motor(r, g);
    }
  }

  // After a step: the part of each hinge's change that its solved rate does not explain (see drift).
  static void measure_drift(const Robot& r, JointGroup& g) {
    if (g.axes.size() == 1) return;  // a lone hinge's rows keep it, as in Exact
    const Vec3 w = to_vec(dBodyGetAngularVel(g.child)) - to_vec(dBodyGetAngularVel(g.parent));
    for (std::size_t i = 0; i < g.axes.size(); ++i)
      g.drift[i] =
          std::remainder(g.angle[i] - g.start[i], 2.0 * std::numbers::pi) - w.dot(g.dual[i]) * r.cycle;
  }

  // Relative rotation of a group's two ends -> hinge angles (kept in g.angle).
  static void update_angles(JointGroup& g) {
    if (g.axes.size() == 1) {
      g.angle[0] = dJointGetHingeAngle(g.constraint);
      return;
    }
    const Mat3 rp = to_mat(dBodyGetRotation(g.parent));
    const Mat3 rc = to_mat(dBodyGetRotation(g.child));
    double q[3] = {0, 0, 0};
    group_angles(rp.transpose() * rc, g.axes, g.angle, q);
    for (int i = 0; i < 3; ++i) g.angle[i] = q[i];
  }

  // Sets the group's motor rows for the coming step: along the dual basis b_j of the current hinge axes,
  // scaled so that row j is hinge j's motor and stops (rate, torque bound, angle, CFM in hinge units).
  // Which motor rows may go without their torque bound this step: not at a stop (ODE then applies FMax as
  // an explicit torque) and well inside the bound in the last step.
  static void plan_motor_bounds(const Robot& r, JointGroup& g) {
    constexpr double kMargin = 0.8;
    for (std::size_t i = 0; i < g.axes.size(); ++i) {
      const robot::JointSpec& js = r.model.joints[g.plan.joints[i]];
      const bool at_stop = g.angle[i] <= js.min_angle || g.angle[i] >= js.max_angle;
      g.unbounded[i] = r.unbounded_motors && !at_stop && std::abs(g.torque[i]) < kMargin * js.max_force;
    }
  }

  // After a step: each row's hinge torque; true when an unbounded row went beyond its bound (it is bounded
  // again and the step must be redone).
  static bool check_motor_bounds(const Robot& r, JointGroup& g) {
    const Vec3 t = to_vec(g.feedback.t1);  // on body 1, the child: sum of row forces along the dual basis
    bool exceeded = false;
    for (std::size_t i = 0; i < g.axes.size(); ++i) {
      g.torque[i] = t.dot(g.world_axis[i]);
      if (g.unbounded[i] && std::abs(g.torque[i]) > r.model.joints[g.plan.joints[i]].max_force) {
        g.unbounded[i] = false;
        exceeded = true;
      }
    }
    return exceeded;
  }

  static void update_group_motor(const Robot& r, JointGroup& g) {
    const std::size_t k = g.axes.size();
    Vec3 a[3], b[3];
    group_world_axes(to_mat(dBodyGetRotation(g.parent)), g.axes, g.angle, a);
    dual_basis(a, k, b);
    const robot::HingeParams& hp = r.model.hinge;
    const double dt = r.cycle;
    for (std::size_t i = 0; i < k; ++i) {
      const robot::JointSpec& js = r.model.joints[g.plan.joints[i]];
      g.world_axis[i] = a[i];
      g.dual[i] = b[i];
      g.start[i] = g.angle[i];
      const double n = b[i].norm();
      const Vec3 u = b[i] / n;
      const int ii = static_cast<int>(i);
      const int o = dParamGroup * ii;
      dJointSetAMotorAxis(g.motor, ii, 0, u.x(), u.y(), u.z());
      dJointSetAMotorAngle(g.motor, ii, g.angle[i] / n);
      dJointSetAMotorParam(g.motor, dParamLoStop + o, -dInfinity);
      dJointSetAMotorParam(g.motor, dParamHiStop + o, dInfinity);
      dJointSetAMotorParam(g.motor, dParamLoStop + o, js.min_angle / n);
      dJointSetAMotorParam(g.motor, dParamHiStop + o, js.max_angle / n);
      dJointSetAMotorParam(g.motor, dParamVel + o, (g.vel[i] - g.drift[i] / dt) / n);
      dJointSetAMotorParam(g.motor, dParamFMax + o, g.unbounded[i] ? dInfinity : js.max_force * n);
      dJointSetAMotorParam(g.motor, dParamCFM + o, hp.cfm / (n * n));
      dJointSetAMotorParam(g.motor, dParamStopCFM + o, hp.stop_cfm / (n * n));
    }
  }

  // Hinge angle now, either mode. A group's angles are refreshed after every step and at build; between
  // steps only rigid moves happen, which keep them.
  static double hinge_angle(const Robot& r, std::size_t j) {
    if (r.joint_group[j] < 0) return dJointGetHingeAngle(r.joints[j]);
    return r.groups[static_cast<std::size_t>(r.joint_group[j])].angle[r.joint_slot[j]];
  }

  // The model body's pose (its centre and orientation, world frame), either mode.
  Eigen::Isometry3d frame_pose(const Robot& r, std::size_t i) const {
    dBodyID b = r.bodies.at(i);
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    const Mat3 rb = to_mat(dBodyGetRotation(b));
    t.translation() = to_vec(dBodyGetPosition(b)) + rb * r.frame_offset[i];
    t.linear() = rb;
    if (r.lumped_group[i] >= 0) {  // a lumped sphere turns with its hinges, not with its carrier
      const JointGroup& g = r.groups[static_cast<std::size_t>(r.lumped_group[i])];
      Mat3 m = to_mat(dBodyGetRotation(g.parent));
      for (int s = 0; s <= r.lumped_slot[i]; ++s)
        m = m * Eigen::AngleAxisd(g.angle[s], g.axes[static_cast<std::size_t>(s)]).toRotationMatrix();
      t.linear() = m;
    }
    return t;
  }

  // --- the step ---------------------------------------------------------------------------------------

  void sample_accelerometers() {
    const double dt = spec.physics.cycle;
    for (auto& rp : robots) {
      Robot& r = *rp;
      dBodyID torso = r.bodies[0];
      Vec3 v = to_vec(dBodyGetLinearVel(torso));
      Mat3 rot = to_mat(dBodyGetRotation(torso));
      if (r.acc_override) {
        v = r.acc_override_velocity;
        rot = r.acc_override_rotation;
        r.acc_override = false;
      }
      if (!r.acc_primed) {  // a new perceptor has no previous velocity: rcssserver3d reads 0 first
        r.sensors.accel.setZero();
        r.acc_primed = true;
      } else {
        r.sensors.accel = rot.transpose() * ((v - r.acc_last_velocity) / dt - spec.physics.gravity);
      }
      r.acc_last_velocity = v;
    }
  }

  void apply_drag() {
    auto drag = [](dBodyID b, double lin, double ang) {
      if (!dBodyIsEnabled(b)) return;
      const dReal* v = dBodyGetLinearVel(b);
      const dReal* w = dBodyGetAngularVel(b);
      dBodyAddForce(b, -lin * v[0], -lin * v[1], -lin * v[2]);
      dBodyAddTorque(b, -ang * w[0], -ang * w[1], -ang * w[2]);
    };
    drag(ball_body, spec.ball.linear_drag, spec.ball.angular_drag);
    for (auto& r : robots)
      for (std::size_t i = 0; i < r->ode_bodies.size(); ++i)
        drag(r->ode_bodies[i], r->model.linear_drag * r->drag_scale[i],
             r->model.angular_drag * r->drag_scale[i]);
  }

  // Collides two geoms and creates up to max_contacts contact joints. c1 / c2 carry the robot side(s).
  int collide(dGeomID g1, dBodyID b1, Robot* r1, const Collider* c1, dGeomID g2, dBodyID b2, Robot* r2,
              const Collider* c2, PairKind kind, bool record) {
    const int n =
        dCollide(g1, g2, static_cast<int>(contact_buffer.size()), &contact_buffer[0].geom, sizeof(dContact));
    for (int i = 0; i < n; ++i) {
      dContact& c = contact_buffer[static_cast<std::size_t>(i)];
      c.surface = surfaces[static_cast<int>(kind)];
      dJointID j = dJointCreateContact(world, contact_group, &c);
      dJointAttach(j, b1, b2);
      if (!record) continue;
      const bool s1 = c1 != nullptr && c1->sensor >= 0;
      const bool s2 = c2 != nullptr && c2->sensor >= 0;
      if (s1 || s2) {
        dJointFeedback* fb = feedback.acquire();
        dJointSetFeedback(j, fb);
        const Vec3 pos = to_vec(c.geom.pos);
        if (s1) sensor_contacts.push_back({r1, c1->sensor, true, fb, pos});
        if (s2) sensor_contacts.push_back({r2, c2->sensor, false, fb, pos});
      }
    }
    return n;
  }

  // Whether two geoms touch, without a contact joint: for an asleep robot against static geoms, where ODE's
  // step would not touch the joint (its only body is disabled, so it is in no island).
  bool touches(dGeomID g1, dGeomID g2) {
    return dCollide(g1, g2, 1, &contact_buffer[0].geom, sizeof(dContact)) > 0;
  }

  // An asleep robot's colliders against the ground and the static boxes. rcssserver3d keeps reporting
  // these pairs (ODE leaves the geoms of disabled bodies enabled, so dSpaceCollide still finds them) and
  // makes contact joints for them, but dWorldStep leaves joints of disabled bodies out of its islands and
  // never writes their dJointFeedback: ForceResistancePerceptor then repeats its last values. Recorded in
  // agent_msgs.txt 52..78 (FRP every percept, c and f frozen at the last awake values, rf 22.59 N and lf
  // 22.60 N) and in rules_agent_T1/T2.txt; FRP stops only once a trainer (pos ..) lifts the feet off the
  // ground (79). This contradicts the spec's "a robot whose bodies ODE has auto-disabled gets no contacts,
  // so no FRP" (2.3, quirk 8): the recordings win. No joints are made: they would change nothing in the
  // step.
  void touch_static_asleep(Robot& r, bool record) {
    for (Collider& c : r.colliders) {
      bool ground_touch = false, obstacle_touch = false;
      if (r.aabb.v[4] <= 0.0 && c.aabb.v[4] <= 0.0) ground_touch = touches(c.geom, ground);
      for (std::size_t o = 0; o < obstacles.size() && !obstacle_touch; ++o)
        obstacle_touch = r.aabb.overlaps(obstacle_aabbs[o]) && c.aabb.overlaps(obstacle_aabbs[o]) &&
                         touches(c.geom, obstacles[o]);
      if (c.sensor >= 0 && (ground_touch || obstacle_touch))
        r.asleep_touch[static_cast<std::size_t>(c.sensor)] = true;
      if (!record) continue;
      if (ground_touch) robot_event(r, c, ContactEvent::Other::Ground);
      if (obstacle_touch) robot_event(r, c, ContactEvent::Other::Obstacle);
    }
  }

  void robot_event(const Robot& r, const Collider& c, ContactEvent::Other other, RobotId other_robot = 0) {
    ContactEvent e;
    e.other = other;
    e.robot = r.id;
    e.body = c.body;
    e.other_robot = other_robot;
    events.push_back(e);
  }

  // One collision pass. record = keep sensor feedback and events (false would serve sub-steps).
  void collide_all(bool record) {
    const bool ball_awake = body_awake(ball_body);
    const Aabb ball_box = geom_aabb(ball_geom);

    // Ball against the ground and the static boxes.
    if (ball_awake) {
      if (ball_box.v[4] <= 0.0)
        collide(ball_geom, ball_body, nullptr, nullptr, ground, nullptr, nullptr, nullptr,
                PairKind::BallGround, record);
      for (std::size_t o = 0; o < obstacles.size(); ++o)
        if (ball_box.overlaps(obstacle_aabbs[o]))
          collide(ball_geom, ball_body, nullptr, nullptr, obstacles[o], nullptr, nullptr, nullptr,
                  PairKind::BallObstacle, record);
    }

    // Refresh the robots' boxes; a robot whose bodies all sleep makes no contact joints with static things
    // (they would be in no island), but its geoms are still tested (touch_static_asleep).
    for (auto& rp : robots) {
      Robot& r = *rp;
      r.awake = false;
      std::fill(r.asleep_touch.begin(), r.asleep_touch.end(), false);
      bool first = true;
      for (Collider& c : r.colliders) {
        c.aabb = geom_aabb(c.geom);
        if (first) {
          r.aabb = c.aabb;
          first = false;
        } else {
          r.aabb.grow(c.aabb);
        }
        r.awake = r.awake || body_awake(c.body_id);
      }
      for (dBodyID b : r.ode_bodies) r.awake = r.awake || body_awake(b);
    }

    for (std::size_t i = 0; i < robots.size(); ++i) {
      Robot& r = *robots[i];
      if (r.colliders.empty()) continue;
      if (r.awake) {
        // Ground.
        if (r.aabb.v[4] <= 0.0) {
          for (Collider& c : r.colliders) {
            if (c.aabb.v[4] > 0.0) continue;
            if (collide(c.geom, c.body_id, &r, &c, ground, nullptr, nullptr, nullptr, PairKind::RobotGround,
                        record) > 0 &&
                record)
              robot_event(r, c, ContactEvent::Other::Ground);
          }
        }
        // Goals and walls.
        for (std::size_t o = 0; o < obstacles.size(); ++o) {
          if (!r.aabb.overlaps(obstacle_aabbs[o])) continue;
          for (Collider& c : r.colliders) {
            if (!c.aabb.overlaps(obstacle_aabbs[o])) continue;
            if (collide(c.geom, c.body_id, &r, &c, obstacles[o], nullptr, nullptr, nullptr,
                        PairKind::RobotObstacle, record) > 0 &&
                record)
              robot_event(r, c, ContactEvent::Other::Obstacle);
          }
        }
      } else {
        touch_static_asleep(r, record);
      }
      // Ball (skipped only when both sleep).
      if ((r.awake || ball_awake) && r.aabb.overlaps(ball_box)) {
        for (Collider& c : r.colliders) {
          if (!c.aabb.overlaps(ball_box)) continue;
          if (collide(c.geom, c.body_id, &r, &c, ball_geom, ball_body, nullptr, nullptr, PairKind::RobotBall,
                      record) > 0 &&
              record)
            robot_event(r, c, ContactEvent::Other::Ball);
        }
      }
      // Other robots (each pair once).
      for (std::size_t k = i + 1; k < robots.size(); ++k) {
        Robot& q = *robots[k];
        if (q.colliders.empty() || !(r.awake || q.awake) || !r.aabb.overlaps(q.aabb)) continue;
        for (Collider& c : r.colliders) {
          if (!c.aabb.overlaps(q.aabb)) continue;
          for (Collider& d : q.colliders) {
            if (!c.aabb.overlaps(d.aabb)) continue;
            if (collide(c.geom, c.body_id, &r, &c, d.geom, d.body_id, &q, &d, PairKind::RobotRobot, record) >
                    0 &&
                record) {
              robot_event(r, c, ContactEvent::Other::Robot, q.id);
              robot_event(q, d, ContactEvent::Other::Robot, r.id);
            }
          }
        }
      }
    }
  }

  // Both modes use dWorldStep. Fast mode's speed comes from its reduced robot (build_reduced: 72 joint rows
  // per Nao instead of 132, ODE's LCP cost growing about with the cube of an island's rows) and from its
  // motor rows going unbounded while far from their bound (fast_step; dSolveLCP's cost is mostly the
  // bounded rows it adds one by one). Measured 2026-12 on this machine, CPU time of one core, standing
  // Naos (tests/sim/speed_report_test.cpp prints both modes in one run): Exact 1 Nao ~3,700 cycles/s,
  // 22 Naos ~168; Fast ~16,000 and ~720 (reduced robot alone: ~11,000 and ~450).
  // dWorldQuickStep, also on the reduced robot, cannot hold a Nao up: at 20-100 iterations and SOR w
  // 0.5-1.3 it falls or blows up (stiff 10 N m motors on light limbs, 1e-8 joint CFM), though at 20
  // iterations it would be 2.6x faster again. Step memory reservation policies measured no gain.
  // fast_iterations and fast_substeps are therefore unused.
  void timed_step(double dt) {
    const auto t0 = std::chrono::steady_clock::now();
    dWorldStep(world, dt);
    ode_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  // Fast mode's step: the merged joints' motor rows go unbounded where their last torque was well inside
  // the bound. If a row's torque then exceeds its bound, the whole world is put back as it was before the
  // step (bodies' poses, velocities, force accumulators), that row is bounded and the step is redone, so
  // the result is the bounded problem's solution either way (an LCP solution strictly inside the bounds is
  // the unbounded one; tests/sim/world_behaviour_test.cpp checks 1e-6 over a falling scuffle). A redo can
  // only reset ODE's auto-disable count of a body the failed attempt put to sleep.
  void fast_step() {
    for (auto& r : robots)
      for (JointGroup& g : r->groups) plan_motor_bounds(*r, g);
    save_bodies();
    for (int attempt = 0;; ++attempt) {
      for (auto& r : robots)
        for (JointGroup& g : r->groups) update_group_motor(*r, g);
      timed_step(spec.physics.cycle);
      bool redo = false;
      for (auto& r : robots)
        for (JointGroup& g : r->groups) redo = check_motor_bounds(*r, g) || redo;
      if (!redo) break;
      ++fast_redos;
      restore_bodies();
    }
  }

  struct SavedBody {
    dBodyID body = nullptr;
    dReal pos[3], quat[4], vel[3], ang[3], force[3], torque[3];
    bool enabled = false;
  };
  std::vector<SavedBody> saved;
  std::size_t fast_redos = 0;  // steps redone with more bounded rows (a measure of the prediction)

  void save_bodies() {
    saved.clear();
    auto save = [this](dBodyID b) {
      SavedBody s;
      s.body = b;
      auto copy = [](const dReal* from, dReal* to, int n) { std::copy(from, from + n, to); };
      copy(dBodyGetPosition(b), s.pos, 3);
      copy(dBodyGetQuaternion(b), s.quat, 4);
      copy(dBodyGetLinearVel(b), s.vel, 3);
      copy(dBodyGetAngularVel(b), s.ang, 3);
      copy(dBodyGetForce(b), s.force, 3);
      copy(dBodyGetTorque(b), s.torque, 3);
      s.enabled = dBodyIsEnabled(b) != 0;
      saved.push_back(s);
    };
    save(ball_body);
    for (auto& r : robots)
      for (dBodyID b : r->ode_bodies) save(b);
  }

  void restore_bodies() {
    for (const SavedBody& s : saved) {
      dBodySetPosition(s.body, s.pos[0], s.pos[1], s.pos[2]);
      dBodySetQuaternion(s.body, s.quat);
      dBodySetLinearVel(s.body, s.vel[0], s.vel[1], s.vel[2]);
      dBodySetAngularVel(s.body, s.ang[0], s.ang[1], s.ang[2]);
      dBodySetForce(s.body, s.force[0], s.force[1], s.force[2]);
      dBodySetTorque(s.body, s.torque[0], s.torque[1], s.torque[2]);
      if (s.enabled && !dBodyIsEnabled(s.body)) dBodyEnable(s.body);
    }
  }

  void read_sensors() {
    for (auto& rp : robots) {
      Robot& r = *rp;
      dBodyID torso = r.bodies[0];
      const Mat3 rot = to_mat(dBodyGetRotation(torso));
      r.sensors.gyro = rot.transpose() * to_vec(dBodyGetAngularVel(torso));
      for (JointGroup& g : r.groups) {
        update_angles(g);
        measure_drift(r, g);
      }
      for (std::size_t j = 0; j < r.joints.size(); ++j)
        r.sensors.joint_angles[j] =
            r.joint_group[j] < 0
                ? dJointGetHingeAngle(r.joints[j])
                : r.groups[static_cast<std::size_t>(r.joint_group[j])].angle[r.joint_slot[j]];
      std::fill(r.force_sum.begin(), r.force_sum.end(), Vec3::Zero());
      std::fill(r.centre_sum.begin(), r.centre_sum.end(), Vec3::Zero());
      std::fill(r.force_weight.begin(), r.force_weight.end(), 0.0);
      std::fill(r.contact_count.begin(), r.contact_count.end(), 0);
    }
    // ForceResistancePerceptor: sum of the contact forces on the body, centre weighted by |force|.
    for (const SensorContact& sc : sensor_contacts) {
      Robot& r = *sc.robot;
      const std::size_t s = static_cast<std::size_t>(sc.sensor);
      const Vec3 f = to_vec(sc.first ? sc.feedback->f1 : sc.feedback->f2);
      const double w = f.norm();
      r.force_sum[s] += f;
      r.centre_sum[s] += w * sc.position;
      r.force_weight[s] += w;
      ++r.contact_count[s];
    }
    for (auto& rp : robots) {
      Robot& r = *rp;
      for (std::size_t s = 0; s < r.sensors.forces.size(); ++s) {
        ForceReading& fr = r.sensors.forces[s];
        fr.touching = r.contact_count[s] > 0;
        if (!fr.touching) {
          // Asleep on the ground: the perceptor reads feedback that dWorldStep no longer writes, i.e. the
          // last values (see touch_static_asleep). Kept in the foot's frame, which is exact for a robot
          // that did not move since; a sleeping robot moved by the trainer with its feet still on the
          // ground would turn rcssserver3d's world-frame f, a detail no recording shows.
          fr = r.asleep_touch[s] ? r.last_fed[s] : ForceReading{};
          fr.touching = r.asleep_touch[s];
          continue;
        }
        const Eigen::Isometry3d frame = frame_pose(r, r.model.force_sensors[s].body);
        const Mat3 rot = frame.linear();
        const Vec3 p = frame.translation();
        const Vec3 centre = r.force_weight[s] > 0.0 ? Vec3(r.centre_sum[s] / r.force_weight[s]) : p;
        fr.force = rot.transpose() * r.force_sum[s];
        fr.center = rot.transpose() * (centre - p);
        r.last_fed[s] = fr;
      }
    }
  }

  void step() {
    ensure_ode_for_this_thread();
    events.clear();
    sensor_contacts.clear();
    feedback.clear();
    sample_accelerometers();
    apply_drag();
    collide_all(true);
    if (spec.physics.mode == PhysicsMode::Fast)
      fast_step();
    else
      timed_step(spec.physics.cycle);
    read_sensors();
    dJointGroupEmpty(contact_group);
    time += spec.physics.cycle;
  }

  // --- moves ----------------------------------------------------------------------------------------

  // Moves every body rigidly so that the torso ends at (p, rot_new); velocities zeroed.
  void rigid_move(Robot& r, const Vec3& p, const Mat3& rot_new) {
    dBodyID torso = r.bodies[0];
    const Vec3 p0 = to_vec(dBodyGetPosition(torso));
    const Mat3 delta = rot_new * to_mat(dBodyGetRotation(torso)).transpose();
    for (dBodyID b : r.ode_bodies) {
      const Vec3 bp = p + delta * (to_vec(dBodyGetPosition(b)) - p0);
      const Mat3 br = delta * to_mat(dBodyGetRotation(b));
      dMatrix3 R;
      to_ode(br, R);
      dBodySetPosition(b, bp.x(), bp.y(), bp.z());
      dBodySetRotation(b, R);
      dBodySetLinearVel(b, 0, 0, 0);
      dBodySetAngularVel(b, 0, 0, 0);
    }
  }

  void remember_for_accelerometer(Robot& r) {
    if (r.acc_override) return;  // the sample sees the state before the first move
    r.acc_override = true;
    r.acc_override_velocity = to_vec(dBodyGetLinearVel(r.bodies[0]));
    r.acc_override_rotation = to_mat(dBodyGetRotation(r.bodies[0]));
  }
};

World::World(SimSpec spec, std::uint64_t seed) : impl_(std::make_unique<Impl>(std::move(spec), seed)) {}
World::~World() = default;

const SimSpec& World::spec() const { return impl_->spec; }
double World::time() const { return impl_->time; }

RobotId World::add_robot(const robot::RobotModel& model, const Eigen::Vector3d& torso_position, double yaw) {
  return impl_->add_robot(model, torso_position, yaw);
}

void World::remove_robot(RobotId id) {
  auto& v = impl_->robots;
  auto it = std::find_if(v.begin(), v.end(), [id](const auto& r) { return r->id == id; });
  if (it == v.end())
    throw std::out_of_range("sim::World::remove_robot: no robot with id " + std::to_string(id));
  dJointGroupEmpty(impl_->contact_group);  // contact joints of the last step may still point at its bodies
  Impl::destroy_robot_bodies(**it);
  v.erase(it);
}

bool World::has_robot(RobotId id) const {
  for (const auto& r : impl_->robots)
    if (r->id == id) return true;
  return false;
}

std::vector<RobotId> World::robots() const {
  std::vector<RobotId> ids;
  ids.reserve(impl_->robots.size());
  for (const auto& r : impl_->robots) ids.push_back(r->id);
  return ids;
}

const robot::RobotModel& World::model(RobotId id) const { return impl_->robot(id).model; }

bool World::set_joint_velocity(RobotId id, std::size_t joint, double rad_per_s) {
  Impl::Robot& r = impl_->robot(id);
  const robot::JointSpec& js = r.model.joints.at(joint);
  const double angle = Impl::hinge_angle(r, joint);
  // rcssserver3d quirk 2: a command arriving while the joint is at or beyond a stop is dropped.
  if (!(angle > js.min_angle && angle < js.max_angle)) return false;
  const double v = std::clamp(rad_per_s, -js.max_speed, js.max_speed);
  if (r.joint_group[joint] < 0)
    dJointSetHingeParam(r.joints[joint], dParamVel, v);
  else  // applied to the group's motor rows before the next step
    r.groups[static_cast<std::size_t>(r.joint_group[joint])].vel[r.joint_slot[joint]] = v;
  // Every accepted command wakes the joint's bodies, zero included: in stand.txt the agent sends 0 rad/s to
  // every joint each cycle and the robot never auto-disables (FRP in every percept for 10 s), while an idle
  // robot does fall asleep (a trainer pos then leaves it hanging, quirk 13).
  dBodyEnable(r.bodies[js.child]);
  dBodyEnable(r.bodies[js.parent]);
  return true;
}

void World::place_robot(RobotId id, const Eigen::Vector3d& torso_position, double yaw) {
  place_robot(id, torso_position, yaw, MoveTiming::BeforeAccelSample);
}

void World::place_robot(RobotId id, const Eigen::Vector3d& torso_position, double yaw, MoveTiming timing) {
  Impl::Robot& r = impl_->robot(id);
  if (timing == MoveTiming::AfterAccelSample) impl_->remember_for_accelerometer(r);
  // No dBodyEnable, like translate_robot: rcssserver3d's beam and trainer (move ..) leave a sleeping robot
  // asleep, hanging where it was put (agent_msgs.txt after the trainer move at ~103: ACC 9.81, GYR 0, no
  // FRP; rules_agent_O1.txt after its beam and its repos). Spec 7.3 and quirk 13.
  impl_->rigid_move(r, torso_position, yaw_rotation(yaw));
}

void World::translate_robot(RobotId id, const Eigen::Vector3d& torso_position) {
  Impl::Robot& r = impl_->robot(id);
  impl_->rigid_move(r, torso_position, to_mat(dBodyGetRotation(r.bodies[0])));  // no dBodyEnable: quirk 13
}

Eigen::Isometry3d World::body_pose(RobotId id, std::size_t body) const {
  return impl_->frame_pose(impl_->robot(id), body);
}

Eigen::Isometry3d World::torso_pose(RobotId id) const { return body_pose(id, 0); }

Eigen::Vector3d World::torso_velocity(RobotId id) const {
  return to_vec(dBodyGetLinearVel(impl_->robot(id).bodies[0]));
}

bool World::robot_enabled(RobotId id) const {
  for (dBodyID b : impl_->robot(id).ode_bodies)
    if (dBodyIsEnabled(b)) return true;
  return false;
}

double World::joint_angle(RobotId id, std::size_t joint) const {
  const Impl::Robot& r = impl_->robot(id);
  static_cast<void>(r.model.joints.at(joint));  // range check
  return Impl::hinge_angle(r, joint);
}

const RobotSensors& World::sensors(RobotId id) const { return impl_->robot(id).sensors; }

void World::set_ball_position(const Eigen::Vector3d& p) {
  dBodySetPosition(impl_->ball_body, p.x(), p.y(), p.z());
  dBodyEnable(impl_->ball_body);
}

void World::set_ball_velocity(const Eigen::Vector3d& v) {
  dBodySetLinearVel(impl_->ball_body, v.x(), v.y(), v.z());
  dBodySetAngularVel(impl_->ball_body, 0, 0, 0);
}

void World::set_ball_angular_velocity(const Eigen::Vector3d& w) {
  dBodySetAngularVel(impl_->ball_body, w.x(), w.y(), w.z());
}

Eigen::Vector3d World::ball_position() const { return to_vec(dBodyGetPosition(impl_->ball_body)); }
Eigen::Vector3d World::ball_velocity() const { return to_vec(dBodyGetLinearVel(impl_->ball_body)); }
Eigen::Vector3d World::ball_angular_velocity() const { return to_vec(dBodyGetAngularVel(impl_->ball_body)); }
bool World::ball_enabled() const { return dBodyIsEnabled(impl_->ball_body) != 0; }

Eigen::Isometry3d World::ball_pose() const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = to_mat(dBodyGetRotation(impl_->ball_body));
  t.translation() = ball_position();
  return t;
}

void World::step() { impl_->step(); }
const std::vector<ContactEvent>& World::contacts() const { return impl_->events; }
double World::ode_seconds() const { return impl_->ode_seconds; }

}  // namespace kicklab::sim
