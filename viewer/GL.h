#pragma once
// OpenGL 3.3 core prototypes without a loader (Mesa/GLVND export them; the build
// defines GL_GLEXT_PROTOTYPES). Include this instead of <GL/gl.h> directly.
#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/gl.h>
#include <GL/glext.h>
