LM3=2
10 -20 30
-1 -1 -1
ID=spec A
SCALE=0.5
LM3=2
1 2 3
NA NA NA
IMAGE=whatever.png
ID=spec B
