// The effect library's registry: one line per effect, in the order of the UI list. Each
// CAPRICCIO_EFFECT(name) refers to `const EffectInfo& name_effect()` defined in its own file.
// Included by registry.cpp only.

// Colour
CAPRICCIO_EFFECT(colour)

// Textures in paper space and in perspective; thresholds
CAPRICCIO_EFFECT(texture)
CAPRICCIO_EFFECT(threshold)

// Solid textures; grading by depth and by height
CAPRICCIO_EFFECT(stacked_planes)
CAPRICCIO_EFFECT(noise)
CAPRICCIO_EFFECT(wood)
CAPRICCIO_EFFECT(marble)
CAPRICCIO_EFFECT(fog)
CAPRICCIO_EFFECT(mist)
CAPRICCIO_EFFECT(halo)
CAPRICCIO_EFFECT(height_grade)

// Light, glow, blur, edges
CAPRICCIO_EFFECT(light)
CAPRICCIO_EFFECT(glow)
CAPRICCIO_EFFECT(blur)
CAPRICCIO_EFFECT(sharpen)
CAPRICCIO_EFFECT(edges)

// Hatching and marks
CAPRICCIO_EFFECT(hatching)
CAPRICCIO_EFFECT(marks)
