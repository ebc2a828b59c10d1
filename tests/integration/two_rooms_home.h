#pragma once
// The two-room home of the integration tests, written by the test: rooms A (x 0..4 m) and B
// (x 4..8 m), both z 0..4 m, joined by a 90 cm door in the shared wall; a 60 cm box in room A
// and, optionally, the 50 cm "Target" box in room B at (7.0, 0.6).
#include <filesystem>
#include <fstream>
#include <string>

namespace toponav::test {

// A unit cube OBJ: Sweet Home 3D rescales every model to the piece's size.
inline const char* kTwoRoomsBoxObj = R"(mtllib box.mtl
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0 0 1
v 1 0 1
v 1 1 1
v 0 1 1
usemtl wood
f 1 4 3 2
f 5 6 7 8
f 1 2 6 5
f 4 8 7 3
f 1 5 8 4
f 2 3 7 6
)";
inline const char* kTwoRoomsBoxMtl = "newmtl wood\nKd 0.6 0.4 0.2\n";

/// Home.xml, box.obj and box.mtl into `dir`.
inline void writeTwoRoomsHome(const std::filesystem::path& dir, bool withTarget) {
  // Plan in cm, y down (toponav z); the wall at x = 400 is 10 cm thick with its door at
  // y 155..245.
  const std::string target =
      "  <pieceOfFurniture name='Target' catalogId='test#target' model='box.obj' x='700' y='60' "
      "width='50' depth='50' height='70'/>\n";
  std::ofstream(dir / "Home.xml")
      << R"(<?xml version='1.0'?>
<home version='5500' name='TwoRooms' wallHeight='250.0'>
  <pieceOfFurniture name='Box' catalogId='test#box' model='box.obj' x='150' y='100' width='60' depth='60' height='80'/>
)" << (withTarget ? target : "")
      << R"(  <doorOrWindow name='Door' catalogId='test#door' model='box.obj' x='400' y='200' angle='1.5707964' width='90' depth='10' height='210' wallThickness='1' wallDistance='0'/>
  <wall id='w0' xStart='0' yStart='0' xEnd='800' yEnd='0' height='250' thickness='10'/>
  <wall id='w1' xStart='800' yStart='0' xEnd='800' yEnd='400' height='250' thickness='10'/>
  <wall id='w2' xStart='800' yStart='400' xEnd='0' yEnd='400' height='250' thickness='10'/>
  <wall id='w3' xStart='0' yStart='400' xEnd='0' yEnd='0' height='250' thickness='10'/>
  <wall id='w4' xStart='400' yStart='0' xEnd='400' yEnd='400' height='250' thickness='10'/>
  <room name='A' floorColor='FF808080'>
    <point x='5' y='5'/><point x='395' y='5'/><point x='395' y='395'/><point x='5' y='395'/>
  </room>
  <room name='B' floorColor='FF808080'>
    <point x='405' y='5'/><point x='795' y='5'/><point x='795' y='395'/><point x='405' y='395'/>
  </room>
</home>
)";
  std::ofstream(dir / "box.obj") << kTwoRoomsBoxObj;
  std::ofstream(dir / "box.mtl") << kTwoRoomsBoxMtl;
}

}  // namespace toponav::test
