// The effect library's registry: one line per effect, in the order of the UI list. Each
// CAPRICCIO_EFFECT(name) refers to `const EffectInfo& name_effect()` defined in its own file.
// Included by registry.cpp only.

// Colour
CAPRICCIO_EFFECT(colour)

// Textures in paper space and in perspective; thresholds
CAPRICCIO_EFFECT(texture)
CAPRICCIO_EFFECT(threshold)

// Solid textures; grading by depth and by height

// Light, glow, blur, edges

// Hatching and marks
