// The effect library's registry: one line per effect, in the order of the UI list. Each
// CAPRICCIO_EFFECT(name) refers to `const EffectInfo& name_effect()` defined in its own file.
// Included by registry.cpp only.

// Colour
CAPRICCIO_EFFECT(colour)

// Textures in paper space and in perspective; thresholds

// Solid textures; grading by depth and by height

// Light, glow, blur, edges
CAPRICCIO_EFFECT(light)
CAPRICCIO_EFFECT(glow)
CAPRICCIO_EFFECT(blur)
CAPRICCIO_EFFECT(sharpen)
CAPRICCIO_EFFECT(edges)

// Hatching and marks
