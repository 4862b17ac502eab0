// The one header through which render/ sees OpenGL. Internal to render/.
//
// How the functions resolve: the core-profile entry points (glGenFramebuffers, glCreateShader,
// glDrawElementsInstanced, ...) are declared by Mesa's <GL/glext.h> when GL_GLEXT_PROTOTYPES is
// defined, and libOSMesa.so.8 exports every one of them (about 1300 gl* symbols, checked with
// `nm -D --defined-only`), dispatching through libglapi to the context made current by
// OSMesaMakeCurrent. So plain linking against OSMesa works and OSMesaGetProcAddress is not
// needed. What must not happen is linking libGL as well: the same symbols then bind to GLVND,
// which knows nothing of OSMesa contexts, and every frame is black.
#pragma once

#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/osmesa.h>  // includes <GL/gl.h>, which includes <GL/glext.h>
