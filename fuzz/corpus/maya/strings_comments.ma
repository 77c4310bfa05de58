//Maya ASCII 2024 scene
requires maya "2024";
currentUnit -l centimeter -a degree -t film;
/* a block
 comment */
fileInfo "application" "maya";
createNode lambert -n ("lam" +
 "bert" + "X");
	setAttr ".c" -type "float3" 0.1 0.2 0.3 // trailing
;
rename -uid "ABC";
