//Maya ASCII 2024 scene
requires maya "2024";
currentUnit -l centimeter -a degree -t film;
createNode ramp -n "r";
	setAttr ".cel[2147483648].ep" 0;
	setAttr -s 2147483648 ".cel";
