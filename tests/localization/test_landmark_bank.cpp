#include <gtest/gtest.h>

#include "core/common/pose2.h"
#include "core/common/rng.h"
#include "core/localization/landmark_bank.h"

using namespace toponav;
using namespace toponav::localization;

namespace {

Descriptor randomDescriptor(RandomStream& r) {
  Descriptor d;
  for (auto& b : d) b = static_cast<std::uint8_t>(r.index(256));
  return d;
}

Descriptor flipBits(Descriptor d, int n) {
  for (int i = 0; i < n; ++i) d[i / 8] ^= static_cast<std::uint8_t>(1u << (i % 8));
  return d;
}

/// 128² view: a wall (structure, id 1) and a textured object (id 5) in a box, both with depth.
Observation texturedView(int shift) {
  Observation o;
  const int w = 128, h = 128;
  o.intrinsics = Intrinsics::fromHfov(w, h, deg2rad(90));
  o.rgb.assign(w * h * 3, 128);
  o.depth.assign(w * h, 4.0f);
  o.ids.assign(w * h, 1);
  o.structureIds = {1};
  RandomStream r(99);
  // Blocky random texture (stable in object coordinates, shifted in the image by `shift`).
  std::vector<std::uint8_t> tex(64 * 64);
  for (int y = 0; y < 64; y += 4)
    for (int x = 0; x < 64; x += 4) {
      const auto c = static_cast<std::uint8_t>(r.index(256));
      for (int dy = 0; dy < 4; ++dy)
        for (int dx = 0; dx < 4; ++dx) tex[(y + dy) * 64 + x + dx] = c;
    }
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      const int u = 30 + shift + x, v = 32 + y;
      const std::size_t i = std::size_t(v) * w + u;
      o.ids[i] = 5;
      o.depth[i] = 2.0f;
      for (int c = 0; c < 3; ++c) o.rgb[3 * i + c] = tex[y * 64 + x];
    }
  return o;
}

}  // namespace

TEST(LandmarkBank, HammingCountsBits) {
  RandomStream r(1);
  const Descriptor a = randomDescriptor(r);
  EXPECT_EQ(hamming(a, a), 0);
  EXPECT_EQ(hamming(a, flipBits(a, 17)), 17);
  Descriptor z{}, f;
  f.fill(0xff);
  EXPECT_EQ(hamming(z, f), 256);
}

TEST(LandmarkBank, NewAnchorsAreNotCorrespondencesInTheirOwnFrame) {
  RandomStream r(2);
  OrbConfig cfg;
  LandmarkBank bank(cfg);
  Anchor a;
  a.descriptor = randomDescriptor(r);
  a.created = 10;
  bank.add(7, {a});
  Keypoint k;
  k.descriptor = flipBits(a.descriptor, 3);
  EXPECT_TRUE(bank.match(7, {&k}, 10).empty());
  const auto m = bank.match(7, {&k}, 11);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].distance, 3);
  EXPECT_EQ(bank.anchors(7)[0].refound, 1);
  EXPECT_TRUE(bank.match(8, {&k}, 11).empty());  // other object's bank is empty
}

TEST(LandmarkBank, RatioTestAndDistanceLimit) {
  RandomStream r(3);
  OrbConfig cfg;
  LandmarkBank bank(cfg);
  const Descriptor base = randomDescriptor(r);
  Anchor a, b;
  a.descriptor = flipBits(base, 10);
  b.descriptor = flipBits(base, 12);  // almost as close: ambiguous
  bank.add(1, {a, b});
  Keypoint k;
  k.descriptor = base;
  EXPECT_TRUE(bank.match(1, {&k}, 1).empty());
  LandmarkBank far(cfg);
  Anchor c;
  c.descriptor = flipBits(base, cfg.maxHamming + 5);
  far.add(1, {c});
  EXPECT_TRUE(far.match(1, {&k}, 1).empty());
  // Each anchor is used by one keypoint only.
  LandmarkBank one(cfg);
  Anchor d;
  d.descriptor = base;
  one.add(1, {d});
  Keypoint k1 = k, k2 = k;
  k2.descriptor = flipBits(base, 2);
  const auto m = one.match(1, {&k2, &k1}, 1);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].keypoint, 1);  // the exact one wins
}

TEST(LandmarkBank, BankSizeIsBoundedKeepingRefoundAnchors) {
  RandomStream r(4);
  OrbConfig cfg;
  cfg.maxBankSize = 10;
  LandmarkBank bank(cfg);
  std::vector<Anchor> first(10);
  for (auto& a : first) a.descriptor = randomDescriptor(r);
  bank.add(3, first);
  Keypoint k;
  k.descriptor = first[4].descriptor;
  ASSERT_EQ(bank.match(3, {&k}, 1).size(), 1u);
  std::vector<Anchor> more(25);
  for (auto& a : more) {
    a.descriptor = randomDescriptor(r);
    a.created = 2;
  }
  bank.add(3, more);
  ASSERT_EQ(bank.anchors(3).size(), 10u);
  EXPECT_EQ(bank.anchors(3)[0].descriptor, first[4].descriptor);
}

TEST(OrbExtractor, KeypointsLieOnObjectsWithDepthAndRefindAfterAShift) {
  for (bool perMask : {false, true}) {
    OrbConfig cfg;
    cfg.perMask = perMask;
    const OrbExtractor orb(cfg);
    const Observation a = texturedView(0), b = texturedView(6);
    const auto ka = orb.extract(a), kb = orb.extract(b);
    ASSERT_GT(ka.size(), 20u) << "perMask " << perMask;
    for (const auto& k : ka) {
      EXPECT_EQ(k.object, 5u);  // never on the wall (structure)
      EXPECT_DOUBLE_EQ(k.camera[2], 2.0);
    }
    LandmarkBank bank(cfg);
    std::vector<Anchor> anchors;
    for (const auto& k : ka) {
      Anchor an;
      an.descriptor = k.descriptor;
      an.map[0] = k.u;  // remember the pixel to check the match geometry
      anchors.push_back(an);
    }
    bank.add(5, anchors);
    std::vector<const Keypoint*> ptr;
    for (const auto& k : kb) ptr.push_back(&k);
    const auto m = bank.match(5, ptr, 1);
    ASSERT_GT(m.size(), 10u);
    int consistent = 0;
    for (const auto& mm : m)
      consistent += std::abs(kb[mm.keypoint].u - bank.anchors(5)[mm.anchor].map[0] - 6.0) < 1.5;
    EXPECT_GT(consistent, 0.8 * m.size());
  }
}

TEST(OrbConfig, RoundTrip) {
  OrbConfig c;
  c.features = 321;
  c.perMask = true;
  OrbConfig d;
  JsonReadContext ctx;
  fromJson(toJson(c), d, ctx);
  EXPECT_EQ(toJson(d), toJson(c));
}
