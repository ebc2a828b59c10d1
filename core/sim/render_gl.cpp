#include "core/sim/render_gl.h"

#include <cstdio>
#include <stdexcept>
#include <vector>

namespace toponav::sim::gl {

namespace {

std::string infoLog(GLuint object, bool isProgram) {
  GLint n = 0;
  if (isProgram)
    glGetProgramiv(object, GL_INFO_LOG_LENGTH, &n);
  else
    glGetShaderiv(object, GL_INFO_LOG_LENGTH, &n);
  std::vector<char> log(static_cast<std::size_t>(n > 1 ? n : 1), '\0');
  if (isProgram)
    glGetProgramInfoLog(object, n, nullptr, log.data());
  else
    glGetShaderInfoLog(object, n, nullptr, log.data());
  return std::string(log.data());
}

GLuint compile(GLenum stage, const char* source, const std::string& name) {
  const GLuint s = glCreateShader(stage);
  glShaderSource(s, 1, &source, nullptr);
  glCompileShader(s);
  GLint ok = GL_FALSE;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    const std::string log = infoLog(s, false);
    glDeleteShader(s);
    throw std::runtime_error("GL: cannot compile the " + name +
                             (stage == GL_VERTEX_SHADER ? " vertex" : " fragment") +
                             " shader: " + log);
  }
  return s;
}

}  // namespace

GLuint linkProgram(const char* vertexSource, const char* fragmentSource, const std::string& name) {
  const GLuint vs = compile(GL_VERTEX_SHADER, vertexSource, name);
  GLuint fs = 0;
  try {
    fs = compile(GL_FRAGMENT_SHADER, fragmentSource, name);
  } catch (...) {
    glDeleteShader(vs);
    throw;
  }
  const GLuint p = glCreateProgram();
  glAttachShader(p, vs);
  glAttachShader(p, fs);
  glLinkProgram(p);
  glDeleteShader(vs);  // flagged; freed with the program
  glDeleteShader(fs);
  GLint ok = GL_FALSE;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    const std::string log = infoLog(p, true);
    glDeleteProgram(p);
    throw std::runtime_error("GL: cannot link the " + name + " program: " + log);
  }
  return p;
}

GLint uniform(GLuint program, const char* name, bool required) {
  const GLint loc = glGetUniformLocation(program, name);
  if (loc < 0 && required)
    throw std::runtime_error(std::string("GL: the program has no uniform '") + name + "'");
  return loc;
}

void checkErrors(const char* where) {
  const GLenum e = glGetError();
  if (e == GL_NO_ERROR) return;
  while (glGetError() != GL_NO_ERROR) {
  }
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%04x", static_cast<unsigned>(e));
  throw std::runtime_error(std::string("GL error ") + buf + " in " + where);
}

}  // namespace toponav::sim::gl
