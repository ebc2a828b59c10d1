#pragma once
// Private to core/sim's renderer: the OpenGL 3.3 core API (Mesa exports every entry point from
// libOSMesa, so prototypes are enough; no loader) and small helpers around programs.

#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES
#endif
#include <GL/gl.h>
#include <GL/glext.h>

#include <string>

namespace toponav::sim::gl {

/// Compiles and links a vertex + fragment program; throws std::runtime_error with the info log.
GLuint linkProgram(const char* vertexSource, const char* fragmentSource, const std::string& name);
/// A uniform's location; throws when `required` and the program has no such (active) uniform.
/// -1 otherwise, which glUniform* ignores.
GLint uniform(GLuint program, const char* name, bool required = true);
/// Throws std::runtime_error naming `where` if the GL error flag is set. Not for the hot path.
void checkErrors(const char* where);

}  // namespace toponav::sim::gl
