#pragma once
// The ODE surface of a contact between two colliders, mixed the way rcssserver3d's ContactJointHandler
// does (spec section 4): mu = infinity always; bounce (with bounce_vel), soft ERP, soft CFM and slip are
// averaged when both sides enable them, taken from the enabling side when one does, else left off.
#include <ode/ode.h>

#include "sim/spec.hpp"

namespace kicklab::sim {

dSurfaceParameters mix_surfaces(const ContactSurface& a, const ContactSurface& b);

}  // namespace kicklab::sim
