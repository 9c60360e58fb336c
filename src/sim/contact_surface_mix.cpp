#include "sim/contact_surface_mix.hpp"

namespace kicklab::sim {
namespace {

// Mixes one surface mode; returns whether the mode is on and writes the mixed value(s).
bool mix_one(bool a_on, double a, bool b_on, double b, double& out) {
  if (a_on && b_on) {
    out = 0.5 * (a + b);
  } else if (a_on) {
    out = a;
  } else if (b_on) {
    out = b;
  } else {
    return false;
  }
  return true;
}

}  // namespace

dSurfaceParameters mix_surfaces(const ContactSurface& a, const ContactSurface& b) {
  dSurfaceParameters s{};
  s.mode = 0;
  s.mu = dInfinity;  // never set in rcssserver3d: 0.5*inf + 0.5*inf
  double v = 0.0;
  if (mix_one(a.bounce_enabled, a.bounce, b.bounce_enabled, b.bounce, v)) {
    s.mode |= dContactBounce;
    s.bounce = v;
    double vel = 0.0;
    mix_one(a.bounce_enabled, a.bounce_vel, b.bounce_enabled, b.bounce_vel, vel);
    s.bounce_vel = vel;
  }
  if (mix_one(a.soft_erp_enabled, a.soft_erp, b.soft_erp_enabled, b.soft_erp, v)) {
    s.mode |= dContactSoftERP;
    s.soft_erp = v;
  }
  if (mix_one(a.soft_cfm_enabled, a.soft_cfm, b.soft_cfm_enabled, b.soft_cfm, v)) {
    s.mode |= dContactSoftCFM;
    s.soft_cfm = v;
  }
  if (mix_one(a.slip_enabled, a.slip, b.slip_enabled, b.slip, v)) {
    s.mode |= dContactSlip1 | dContactSlip2;
    s.slip1 = v;
    s.slip2 = v;
  }
  return s;
}

}  // namespace kicklab::sim
