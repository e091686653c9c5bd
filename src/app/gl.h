#pragma once
// The OpenGL 3.3 core API for the app. On Linux, GLVND's libOpenGL exports every core entry point
// and dispatches to the current context, so the prototypes are linked directly, with no loader.
#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/glcorearb.h>
