//Maya ASCII 2024 scene
requires maya "2024";
currentUnit -l centimeter -a degree -t film;
createNode rgbToHsv -n "h";
	setAttr ".ir" -type "float3" 1 0 0;
createNode hsvToRgb -n "back";
connectAttr "h.oh" "back.i";
createNode contrast -n "k";
connectAttr "back.o" "k.v";
createNode surfaceShader -n "hsv";
connectAttr "k.ov" "hsv.oc";
