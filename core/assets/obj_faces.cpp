#include "core/assets/obj_faces.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "core/assets/polygon.h"

namespace toponav::assets {

namespace {

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r'; }

std::vector<std::string> tokens(const std::string& text, std::size_t from, std::size_t to) {
  std::vector<std::string> out;
  for (std::size_t i = from; i < to;) {
    while (i < to && isSpace(text[i])) ++i;
    const std::size_t s = i;
    while (i < to && !isSpace(text[i])) ++i;
    if (i > s) out.push_back(text.substr(s, i - s));
  }
  return out;
}

// The vertex a face token ("7", "7/2", "-3//1") names, or -1.
long vertexOf(const std::string& token, std::size_t known) {
  char* end = nullptr;
  const long i = std::strtol(token.c_str(), &end, 10);
  if (end == token.c_str() || (*end != '\0' && *end != '/')) return -1;
  const long at = i > 0 ? i - 1 : static_cast<long>(known) + i;  // negative: relative
  return i != 0 && at >= 0 && at < static_cast<long>(known) ? at : -1;
}

// "f a b c" lines for the face's triangles, or "" to keep the face.
std::string triangles(const std::vector<std::string>& corners,
                      const std::vector<std::array<double, 3>>& v, std::uint64_t& budget) {
  std::vector<std::array<double, 3>> p;
  for (const std::string& t : corners) {
    const long i = vertexOf(t, v.size());
    if (i < 0) return "";
    p.push_back(v[static_cast<std::size_t>(i)]);
  }
  std::array<double, 3> n{0, 0, 0};  // Newell's normal: the face's plane, robust to noise
  for (std::size_t k = 0; k < p.size(); ++k) {
    const auto& a = p[k];
    const auto& b = p[(k + 1) % p.size()];
    n[0] += (a[1] - b[1]) * (a[2] + b[2]);
    n[1] += (a[2] - b[2]) * (a[0] + b[0]);
    n[2] += (a[0] - b[0]) * (a[1] + b[1]);
  }
  int drop = 0;  // project along the normal's largest component
  for (int k = 1; k < 3; ++k)
    if (std::abs(n[k]) > std::abs(n[drop])) drop = k;
  const int u = (drop + 1) % 3, w = (drop + 2) % 3;
  std::vector<Vec2> outline;
  for (const auto& q : p) {
    if (!std::isfinite(q[0]) || !std::isfinite(q[1]) || !std::isfinite(q[2])) return "";
    outline.push_back({q[u], q[w]});
  }
  std::string out;
  for (const auto& t : triangulatePolygon(outline, &budget))
    out += "f " + corners[t[0]] + " " + corners[t[1]] + " " + corners[t[2]] + "\n";
  return out;
}

}  // namespace

std::size_t countTokens(const std::string& text, std::size_t from, std::size_t to) {
  std::size_t n = 0;
  bool inToken = false;
  for (std::size_t i = from; i < to; ++i) {
    const bool space = isSpace(text[i]);
    n += !space && !inToken;
    inToken = !space;
  }
  return n;
}

std::string splitLargeFaces(const std::string& text) {
  std::vector<std::array<double, 3>> vertices;
  std::uint64_t budget = kTriangulationBudget;  // for faces that cross themselves
  std::string out;
  std::size_t copied = 0;  // text before this is in `out`
  forEachVertexOrFace(text, [&](char keyword, std::size_t start, std::size_t end, std::size_t) {
    if (keyword == 'v') {
      std::array<double, 3> q{NAN, NAN, NAN};
      const auto t = tokens(text, start + 1, end);
      for (std::size_t k = 0; k < 3 && k < t.size(); ++k) q[k] = std::strtod(t[k].c_str(), nullptr);
      vertices.push_back(q);
      return true;
    }
    if (countTokens(text, start + 1, end) <= kEarClippingMaxPoints) return true;
    const std::string tris = triangles(tokens(text, start + 1, end), vertices, budget);
    if (!tris.empty()) {
      out.append(text, copied, start - copied);
      out += tris;
      copied = std::min(end + 1, text.size());
    }
    return true;
  });
  if (copied == 0) return text;
  out.append(text, copied, std::string::npos);
  return out;
}

}  // namespace toponav::assets
