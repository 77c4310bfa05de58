//Maya ASCII 2024 scene
//Name: toon.ma
// A toon network the way it is built in Maya's Hypershade: the surface luminance picks one
// of three tones on a ramp without interpolation, the facing ratio draws an ink rim on a
// second ramp, and a layeredTexture multiplies the rim over the tones.
requires maya "2024";
currentUnit -l centimeter -a degree -t film;
createNode surfaceLuminance -n "light";
createNode ramp -n "tones";
	setAttr ".in" 0;
	setAttr -s 3 ".cel";
	setAttr ".cel[0].ep" 0;
	setAttr ".cel[0].ec" -type "float3" 0.08 0.1 0.25 ;
	setAttr ".cel[1].ep" 0.35;
	setAttr ".cel[1].ec" -type "float3" 0.45 0.3 0.55 ;
	setAttr ".cel[2].ep" 0.7;
	setAttr ".cel[2].ec" -type "float3" 0.95 0.8 0.55 ;
createNode samplerInfo -n "view";
createNode ramp -n "rim";
	setAttr ".in" 0;
	setAttr -s 2 ".cel";
	setAttr ".cel[0:1].ep" 0 0.25;
	setAttr ".cel[0:1].ec" -type "float3" 0.02 0.02 0.03 1 1 1 ;
createNode layeredTexture -n "inked";
	setAttr -s 2 ".cs";
	setAttr ".cs[0].bm" 6;
	setAttr ".cs[1].bm" 0;
createNode surfaceShader -n "toon";
createNode shadingEngine -n "toonSG";
connectAttr "light.ov" "tones.uv.v";
connectAttr "view.fr" "rim.vCoord";
connectAttr "rim.oc" "inked.cs[0].c";
connectAttr "tones.oc" "inked.cs[1].c";
connectAttr "inked.oc" "toon.oc";
connectAttr "toon.oc" "toonSG.ss";
// End of toon.ma
