<?xml version='1.0'?>
<home version='5500' name='TwoRooms' wallHeight='250.0'>
  <pieceOfFurniture name='Box' catalogId='test#box' model='box.obj' x='150' y='100' width='60' depth='60' height='80'/>
  <doorOrWindow name='Door' catalogId='test#door' model='box.obj' x='400' y='200' angle='1.5707964' width='90' depth='10' height='210' wallThickness='1' wallDistance='0'/>
  <wall id='w0' xStart='0' yStart='0' xEnd='800' yEnd='0' height='250' thickness='10'/>
  <wall id='w1' xStart='800' yStart='0' xEnd='800' yEnd='400' height='250' thickness='10' arcExtent='0.5'/>
  <room name='A' floorColor='FF808080'>
    <point x='5' y='5'/><point x='395' y='5'/><point x='395' y='395'/><point x='5' y='395'/>
  </room>
</home>
