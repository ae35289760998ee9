#version 330 core
// One step of the simulated weather (the host's SimulationPass, docs/weather.md): a column model per texel of
// the tiling weather map, state = (vapour q_v, cloud water q_c, buoyancy b [K], 0).
//
//   advection   (q_v, q_c)(x) <- (q_v, q_c)(x - wind dt)     (semi-Lagrangian, bilinear, periodic)
//   heating     db/dt = k_heat * strength * heating(x) * I(t) - b / tau_b
//               (b is the excess of the air near the ground, bound to it: not advected)
//   ground      dq_v/dt = exchange(x) * (wetness(x) q_ground - q_v) / tau_ground
//   condensing  C = k_cond * max(b - b_base, 0) * q_v        (thermals that reach the cloud base)
//   evaporating E = q_c / tau_evap * (1 - smoothstep(0, b_base, b)) + q_c / tau_mix
//               (fast where the air no longer rises; slowly everywhere, mixed with the dry air around)
//   q_v += (E - C) dt,  q_c += (C - E) dt
//
// I(t) is the sunlight on level ground (sin of the sun's elevation, 0 at night). Condensation and
// evaporation move water between q_v and q_c only, so without the ground's exchange the total water is
// what the advection keeps. b_base rises with the lapse rate's stability: in stable air thermals need more
// excess to reach the base.
//
// Reference: the bulk cloud physics of Harris et al., "Simulation of Cloud Dynamics on Graphics Hardware"
// (Graphics Hardware 2003), reduced to a column per texel.

#include "params.glsl"
#include "../common/math.glsl"

uniform sampler2D u_state;
uniform sampler2D u_surface;
uniform float u_stepSeconds;   // simulated seconds per step [s]
uniform vec2 u_windUv;         // the wind [tiles/s]
uniform float u_insolation;    // sunlight on level ground, 0..1

out vec4 o_state;

const float K_HEAT = 2.0e-3;     // buoyancy gained per second under the overhead sun [K/s]
const float TAU_B = 1800.0;      // buoyancy's relaxation [s]
const float Q_GROUND = 0.8;      // vapour over wet ground
const float TAU_GROUND = 7200.0; // the ground's exchange [s]
const float K_COND = 2.0e-4;     // condensation per kelvin of excess [1/(K s)]
const float TAU_EVAP = 1200.0;   // cloud water's evaporation in sinking air [s]
const float TAU_MIX = 2400.0;    // and its mixing with the dry air around [s]

void main() {
    vec2 uv = gl_FragCoord.xy / u_targetSize;
    float dt = u_stepSeconds;
    vec2 q = texture(u_state, uv - u_windUv * dt).rg;
    vec4 ground = texture(u_surface, uv);
    float qv = q.x, qc = q.y, b = texture(u_state, uv).b;
    // Stability: 6 K/km (about the moist adiabat near the ground) needs 1 K of excess; stabler air more.
    float bBase = clamp(1.0 + 0.4 * (6.0 - u_lapseRate), 0.3, 3.0);
    b += dt * (K_HEAT * u_thermalStrength * ground.r * u_insolation - b / TAU_B);
    qv += dt * ground.b * (ground.g * Q_GROUND - qv) / TAU_GROUND;
    float c = min(K_COND * max(b - bBase, 0.0) * qv * dt, qv);
    float e = min(qc * ((1.0 - smoothstep(0.0, bBase, b)) / TAU_EVAP + 1.0 / TAU_MIX) * dt, qc);
    o_state = vec4(qv - c + e, qc + c - e, b, 0.0);
}
