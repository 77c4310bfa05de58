//Maya ASCII 2024 scene
requires maya "2024";
currentUnit -l centimeter -a degree -t film;
createNode samplerInfo -n "info";
createNode reverse -n "rev";
connectAttr "info.fr" "rev.ix";
createNode surfaceShader -n "rim";
connectAttr "rev.o" "rim.oc";
