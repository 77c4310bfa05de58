//Maya ASCII 2024 scene
requires maya "2024";
currentUnit -l centimeter -a degree -t film;
createNode colorComposite -n "mystery";
	setAttr ".ca" -type "float3" 0.1 0.2 0.3;
createNode lambert -n "mat";
connectAttr "mystery.oc" "mat.c";
