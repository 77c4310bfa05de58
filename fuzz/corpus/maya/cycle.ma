//Maya ASCII 2024 scene
requires maya "2024";
currentUnit -l centimeter -a degree -t film;
createNode blendColors -n "b1";
createNode blendColors -n "b2";
createNode lambert -n "m";
connectAttr "b1.op" "b2.c1";
connectAttr "b2.op" "b1.c1";
connectAttr "b1.op" "m.c";
