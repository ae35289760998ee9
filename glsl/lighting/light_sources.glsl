// Which lights reach the clouds (LIGHT_SOURCES, the schema's light_sources): the sun, the sky,
// or both. One switch for the real-time march and the path tracer alike, so that each term can
// be compared with its truth alone (playground compare): the sun's octaves and the diffuse
// sunlight under a deck follow SUN_LIGHT, the sky's light from above and below SKY_LIGHT.

#include "params.glsl"

#if LIGHT_SOURCES == LIGHT_SOURCES_SKY
const float SUN_LIGHT = 0.0;
#else
const float SUN_LIGHT = 1.0;
#endif
#if LIGHT_SOURCES == LIGHT_SOURCES_SUN
const float SKY_LIGHT = 0.0;
#else
const float SKY_LIGHT = 1.0;
#endif
