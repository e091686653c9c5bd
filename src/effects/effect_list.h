// The effect library's registry: one line per effect, in the order of the UI list. Each
// CAPRICCIO_EFFECT(name) refers to `const EffectInfo& name_effect()` defined in its own file.
// Included by registry.cpp only.
CAPRICCIO_EFFECT(colour)
