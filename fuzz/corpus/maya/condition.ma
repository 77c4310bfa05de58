//Maya ASCII 2024 scene
requires maya "2024";
currentUnit -l centimeter -a degree -t film;
createNode condition -n "c";
	setAttr ".ft" 2;
	setAttr ".st" 1;
	setAttr ".op" 2;
createNode surfaceShader -n "cond";
connectAttr "c.oc" "cond.oc";
