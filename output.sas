begin_version
3
end_version
begin_metric
1
end_metric
76
begin_variable
var0
-1
2
Atom removed(o8)
NegatedAtom removed(o8)
end_variable
begin_variable
var1
-1
2
Atom removed(o7)
NegatedAtom removed(o7)
end_variable
begin_variable
var2
-1
2
Atom removed(o3)
NegatedAtom removed(o3)
end_variable
begin_variable
var3
-1
2
Atom removed(o2)
NegatedAtom removed(o2)
end_variable
begin_variable
var4
-1
2
Atom removed(o10)
NegatedAtom removed(o10)
end_variable
begin_variable
var5
-1
2
Atom removed(o1)
NegatedAtom removed(o1)
end_variable
begin_variable
var6
0
2
Atom new-axiom@1(o5)
NegatedAtom new-axiom@1(o5)
end_variable
begin_variable
var7
0
2
Atom new-axiom@1(o11)
NegatedAtom new-axiom@1(o11)
end_variable
begin_variable
var8
0
2
Atom new-axiom@2(dir3, o5)
NegatedAtom new-axiom@2(dir3, o5)
end_variable
begin_variable
var9
0
2
Atom new-axiom@2(dir2, o5)
NegatedAtom new-axiom@2(dir2, o5)
end_variable
begin_variable
var10
0
2
Atom new-axiom@2(dir4, o5)
NegatedAtom new-axiom@2(dir4, o5)
end_variable
begin_variable
var11
0
2
Atom new-axiom@2(dir1, o1)
NegatedAtom new-axiom@2(dir1, o1)
end_variable
begin_variable
var12
0
2
Atom new-axiom@2(dir2, o11)
NegatedAtom new-axiom@2(dir2, o11)
end_variable
begin_variable
var13
0
2
Atom new-axiom@2(dir3, o11)
NegatedAtom new-axiom@2(dir3, o11)
end_variable
begin_variable
var14
-1
2
Atom block_grasp(o11, o5)
NegatedAtom block_grasp(o11, o5)
end_variable
begin_variable
var15
-1
2
Atom block_grasp(o5, o11)
NegatedAtom block_grasp(o5, o11)
end_variable
begin_variable
var16
-1
2
Atom block_push(o11, o5, dir3)
NegatedAtom block_push(o11, o5, dir3)
end_variable
begin_variable
var17
-1
2
Atom block_push(o11, o5, dir4)
NegatedAtom block_push(o11, o5, dir4)
end_variable
begin_variable
var18
-1
2
Atom block_push(o5, o11, dir3)
NegatedAtom block_push(o5, o11, dir3)
end_variable
begin_variable
var19
0
2
Atom new-axiom@2(dir2, o12)
NegatedAtom new-axiom@2(dir2, o12)
end_variable
begin_variable
var20
0
2
Atom new-axiom@2(dir4, o13)
NegatedAtom new-axiom@2(dir4, o13)
end_variable
begin_variable
var21
0
2
Atom new-axiom@2(dir3, o4)
NegatedAtom new-axiom@2(dir3, o4)
end_variable
begin_variable
var22
0
2
Atom new-axiom@1(o9)
NegatedAtom new-axiom@1(o9)
end_variable
begin_variable
var23
0
2
Atom new-axiom@1(o6)
NegatedAtom new-axiom@1(o6)
end_variable
begin_variable
var24
0
2
Atom new-axiom@2(dir2, o1)
NegatedAtom new-axiom@2(dir2, o1)
end_variable
begin_variable
var25
-1
2
Atom block_push(o1, o11, dir2)
NegatedAtom block_push(o1, o11, dir2)
end_variable
begin_variable
var26
-1
2
Atom block_push(o1, o5, dir2)
NegatedAtom block_push(o1, o5, dir2)
end_variable
begin_variable
var27
-1
2
Atom block_push(o5, o1, dir1)
NegatedAtom block_push(o5, o1, dir1)
end_variable
begin_variable
var28
0
2
Atom new-axiom@1(o0)
NegatedAtom new-axiom@1(o0)
end_variable
begin_variable
var29
0
2
Atom new-axiom@2(dir3, o8)
NegatedAtom new-axiom@2(dir3, o8)
end_variable
begin_variable
var30
0
2
Atom new-axiom@2(dir4, o8)
NegatedAtom new-axiom@2(dir4, o8)
end_variable
begin_variable
var31
0
2
Atom new-axiom@2(dir1, o0)
NegatedAtom new-axiom@2(dir1, o0)
end_variable
begin_variable
var32
0
2
Atom new-axiom@2(dir1, o6)
NegatedAtom new-axiom@2(dir1, o6)
end_variable
begin_variable
var33
0
2
Atom new-axiom@2(dir3, o9)
NegatedAtom new-axiom@2(dir3, o9)
end_variable
begin_variable
var34
0
2
Atom new-axiom@2(dir4, o9)
NegatedAtom new-axiom@2(dir4, o9)
end_variable
begin_variable
var35
-1
2
Atom on(o4, o13)
NegatedAtom on(o4, o13)
end_variable
begin_variable
var36
0
2
Atom new-axiom@4(o4)
NegatedAtom new-axiom@4(o4)
end_variable
begin_variable
var37
-1
2
Atom on(o12, o13)
NegatedAtom on(o12, o13)
end_variable
begin_variable
var38
0
2
Atom new-axiom@0(o13)
NegatedAtom new-axiom@0(o13)
end_variable
begin_variable
var39
0
2
Atom new-axiom@3(o13)
NegatedAtom new-axiom@3(o13)
end_variable
begin_variable
var40
0
2
Atom new-axiom@4(o12)
NegatedAtom new-axiom@4(o12)
end_variable
begin_variable
var41
-1
2
Atom block_push(o13, o4, dir3)
NegatedAtom block_push(o13, o4, dir3)
end_variable
begin_variable
var42
0
2
Atom new-axiom@2(dir4, o7)
NegatedAtom new-axiom@2(dir4, o7)
end_variable
begin_variable
var43
0
2
Atom new-axiom@2(dir1, o7)
NegatedAtom new-axiom@2(dir1, o7)
end_variable
begin_variable
var44
0
2
Atom new-axiom@2(dir2, o3)
NegatedAtom new-axiom@2(dir2, o3)
end_variable
begin_variable
var45
-1
2
Atom block_push(o3, o7, dir1)
NegatedAtom block_push(o3, o7, dir1)
end_variable
begin_variable
var46
-1
2
Atom block_push(o7, o3, dir2)
NegatedAtom block_push(o7, o3, dir2)
end_variable
begin_variable
var47
-1
2
Atom block_push(o6, o1, dir2)
NegatedAtom block_push(o6, o1, dir2)
end_variable
begin_variable
var48
-1
2
Atom block_grasp(o6, o9)
NegatedAtom block_grasp(o6, o9)
end_variable
begin_variable
var49
-1
2
Atom block_push(o6, o9, dir3)
NegatedAtom block_push(o6, o9, dir3)
end_variable
begin_variable
var50
-1
2
Atom block_push(o6, o9, dir4)
NegatedAtom block_push(o6, o9, dir4)
end_variable
begin_variable
var51
-1
2
Atom block_push(o12, o13, dir4)
NegatedAtom block_push(o12, o13, dir4)
end_variable
begin_variable
var52
-1
2
Atom block_push(o2, o12, dir2)
NegatedAtom block_push(o2, o12, dir2)
end_variable
begin_variable
var53
-1
2
Atom block_push(o2, o7, dir4)
NegatedAtom block_push(o2, o7, dir4)
end_variable
begin_variable
var54
-1
2
Atom block_grasp(o8, o0)
NegatedAtom block_grasp(o8, o0)
end_variable
begin_variable
var55
-1
2
Atom block_push(o0, o8, dir3)
NegatedAtom block_push(o0, o8, dir3)
end_variable
begin_variable
var56
-1
2
Atom block_push(o0, o8, dir4)
NegatedAtom block_push(o0, o8, dir4)
end_variable
begin_variable
var57
-1
2
Atom block_push(o8, o0, dir1)
NegatedAtom block_push(o8, o0, dir1)
end_variable
begin_variable
var58
-1
2
Atom block_grasp(o9, o6)
NegatedAtom block_grasp(o9, o6)
end_variable
begin_variable
var59
-1
2
Atom block_push(o9, o6, dir1)
NegatedAtom block_push(o9, o6, dir1)
end_variable
begin_variable
var60
-1
2
Atom ik_unfeasible_dir(o10, dir1)
NegatedAtom ik_unfeasible_dir(o10, dir1)
end_variable
begin_variable
var61
-1
2
Atom ik_unfeasible_dir(o2, dir1)
NegatedAtom ik_unfeasible_dir(o2, dir1)
end_variable
begin_variable
var62
-1
2
Atom ik_unfeasible_dir(o6, dir2)
NegatedAtom ik_unfeasible_dir(o6, dir2)
end_variable
begin_variable
var63
-1
2
Atom ik_unfeasible_dir(o8, dir3)
NegatedAtom ik_unfeasible_dir(o8, dir3)
end_variable
begin_variable
var64
-1
2
Atom ik_unfeasible_dir(o8, dir4)
NegatedAtom ik_unfeasible_dir(o8, dir4)
end_variable
begin_variable
var65
-1
2
Atom ik_unfeasible_grasp(o12)
NegatedAtom ik_unfeasible_grasp(o12)
end_variable
begin_variable
var66
-1
2
Atom ik_unfeasible_grasp(o4)
NegatedAtom ik_unfeasible_grasp(o4)
end_variable
begin_variable
var67
-1
2
Atom ik_unfeasible_grasp(o9)
NegatedAtom ik_unfeasible_grasp(o9)
end_variable
begin_variable
var68
-1
2
Atom removed(o5)
NegatedAtom removed(o5)
end_variable
begin_variable
var69
-1
2
Atom removed(o11)
NegatedAtom removed(o11)
end_variable
begin_variable
var70
-1
2
Atom removed(o6)
NegatedAtom removed(o6)
end_variable
begin_variable
var71
-1
2
Atom removed(o0)
NegatedAtom removed(o0)
end_variable
begin_variable
var72
-1
2
Atom removed(o12)
NegatedAtom removed(o12)
end_variable
begin_variable
var73
-1
2
Atom removed(o4)
NegatedAtom removed(o4)
end_variable
begin_variable
var74
-1
2
Atom removed(o13)
NegatedAtom removed(o13)
end_variable
begin_variable
var75
-1
2
Atom removed(o9)
NegatedAtom removed(o9)
end_variable
0
begin_state
1
1
1
1
1
1
1
1
1
1
1
1
1
1
0
0
0
0
0
1
1
1
1
1
1
0
0
0
1
1
1
1
1
1
1
0
1
0
1
1
1
0
1
1
1
0
0
0
0
0
0
0
0
0
0
0
0
0
0
0
0
0
0
0
0
0
0
0
1
1
1
1
1
1
1
1
end_state
begin_goal
14
0 0
1 0
2 0
3 0
4 0
5 0
68 0
69 0
70 0
71 0
72 0
73 0
74 0
75 0
end_goal
70
begin_operator
grasp o0
1
28 1
11
0 55 -1 1
0 56 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
0 71 -1 0
1
end_operator
begin_operator
grasp o1
0
11
0 25 -1 1
0 26 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
0 5 -1 0
1
end_operator
begin_operator
grasp o10
0
9
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
0 4 -1 0
1
end_operator
begin_operator
grasp o11
1
7 1
12
0 14 -1 1
0 16 -1 1
0 17 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
0 69 -1 0
1
end_operator
begin_operator
grasp o12
1
65 1
10
0 51 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 66 -1 1
0 67 -1 1
0 37 -1 1
0 72 -1 0
1
end_operator
begin_operator
grasp o13
1
38 1
10
0 41 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
0 74 -1 0
1
end_operator
begin_operator
grasp o2
0
11
0 52 -1 1
0 53 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
0 3 -1 0
1
end_operator
begin_operator
grasp o3
0
10
0 45 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
0 2 -1 0
1
end_operator
begin_operator
grasp o4
1
66 1
9
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 67 -1 1
0 35 -1 1
0 73 -1 0
1
end_operator
begin_operator
grasp o5
1
6 1
12
0 15 -1 1
0 27 -1 1
0 18 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
0 68 -1 0
1
end_operator
begin_operator
grasp o6
1
23 1
13
0 48 -1 1
0 47 -1 1
0 49 -1 1
0 50 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
0 70 -1 0
1
end_operator
begin_operator
grasp o7
0
10
0 46 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
0 1 -1 0
1
end_operator
begin_operator
grasp o8
0
11
0 54 -1 1
0 57 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
0 0 -1 0
1
end_operator
begin_operator
grasp o9
2
67 1
22 1
10
0 58 -1 1
0 59 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 75 -1 0
1
end_operator
begin_operator
push o0 dir1
1
31 1
12
0 54 -1 1
0 55 -1 1
0 56 -1 1
0 57 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
124
end_operator
begin_operator
push o0 dir2
0
12
0 54 -1 1
0 55 -1 1
0 56 -1 1
0 57 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
127
end_operator
begin_operator
push o0 dir3
0
12
0 54 -1 1
0 55 -1 1
0 56 -1 1
0 57 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
40
end_operator
begin_operator
push o0 dir4
0
12
0 54 -1 1
0 55 -1 1
0 56 -1 1
0 57 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
1
end_operator
begin_operator
push o1 dir1
1
11 1
12
0 25 -1 1
0 26 -1 1
0 27 -1 1
0 47 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
36
end_operator
begin_operator
push o1 dir2
1
24 1
12
0 25 -1 1
0 26 -1 1
0 27 -1 1
0 47 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
1
end_operator
begin_operator
push o1 dir3
0
12
0 25 -1 1
0 26 -1 1
0 27 -1 1
0 47 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
1
end_operator
begin_operator
push o1 dir4
0
12
0 25 -1 1
0 26 -1 1
0 27 -1 1
0 47 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
2
end_operator
begin_operator
push o10 dir1
1
60 1
7
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
5
end_operator
begin_operator
push o10 dir2
0
8
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
7
end_operator
begin_operator
push o10 dir3
0
8
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
24
end_operator
begin_operator
push o10 dir4
0
8
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
1
end_operator
begin_operator
push o11 dir1
0
14
0 14 -1 1
0 15 -1 1
0 25 -1 1
0 16 -1 1
0 17 -1 1
0 18 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
4
end_operator
begin_operator
push o11 dir2
1
12 1
14
0 14 -1 1
0 15 -1 1
0 25 -1 1
0 16 -1 1
0 17 -1 1
0 18 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
26
end_operator
begin_operator
push o11 dir3
1
13 1
14
0 14 -1 1
0 15 -1 1
0 25 -1 1
0 16 -1 1
0 17 -1 1
0 18 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
58
end_operator
begin_operator
push o11 dir4
0
14
0 14 -1 1
0 15 -1 1
0 25 -1 1
0 16 -1 1
0 17 -1 1
0 18 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
1
end_operator
begin_operator
push o12 dir1
1
40 1
10
0 51 -1 1
0 52 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
11
end_operator
begin_operator
push o12 dir2
2
19 1
40 1
10
0 51 -1 1
0 52 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
2
end_operator
begin_operator
push o12 dir3
1
40 1
10
0 51 -1 1
0 52 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
8
end_operator
begin_operator
push o12 dir4
1
40 1
10
0 51 -1 1
0 52 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
1
end_operator
begin_operator
push o13 dir1
1
39 1
10
0 51 -1 1
0 41 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
1
end_operator
begin_operator
push o13 dir2
1
39 1
10
0 51 -1 1
0 41 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
127
end_operator
begin_operator
push o13 dir3
1
39 1
10
0 51 -1 1
0 41 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
25
end_operator
begin_operator
push o13 dir4
2
20 1
39 1
10
0 51 -1 1
0 41 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
8
end_operator
begin_operator
push o2 dir1
1
61 1
9
0 52 -1 1
0 53 -1 1
0 60 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
21
end_operator
begin_operator
push o2 dir2
0
10
0 52 -1 1
0 53 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
1
end_operator
begin_operator
push o2 dir3
0
10
0 52 -1 1
0 53 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
1
end_operator
begin_operator
push o2 dir4
0
10
0 52 -1 1
0 53 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
2
end_operator
begin_operator
push o3 dir1
0
10
0 45 -1 1
0 46 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
20
end_operator
begin_operator
push o3 dir2
1
44 1
10
0 45 -1 1
0 46 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
1
end_operator
begin_operator
push o3 dir3
0
10
0 45 -1 1
0 46 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
5
end_operator
begin_operator
push o3 dir4
0
10
0 45 -1 1
0 46 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
1
end_operator
begin_operator
push o4 dir1
1
36 1
9
0 41 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
9
end_operator
begin_operator
push o4 dir2
1
36 1
9
0 41 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
1
end_operator
begin_operator
push o4 dir3
2
21 1
36 1
9
0 41 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
88
end_operator
begin_operator
push o4 dir4
1
36 1
9
0 41 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
11
end_operator
begin_operator
push o5 dir1
0
15
0 14 -1 1
0 15 -1 1
0 26 -1 1
0 16 -1 1
0 17 -1 1
0 27 -1 1
0 18 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
1
end_operator
begin_operator
push o5 dir2
1
9 1
15
0 14 -1 1
0 15 -1 1
0 26 -1 1
0 16 -1 1
0 17 -1 1
0 27 -1 1
0 18 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
1
end_operator
begin_operator
push o5 dir3
1
8 1
15
0 14 -1 1
0 15 -1 1
0 26 -1 1
0 16 -1 1
0 17 -1 1
0 27 -1 1
0 18 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
10
end_operator
begin_operator
push o5 dir4
1
10 1
15
0 14 -1 1
0 15 -1 1
0 26 -1 1
0 16 -1 1
0 17 -1 1
0 27 -1 1
0 18 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
1
end_operator
begin_operator
push o6 dir1
1
32 1
14
0 48 -1 1
0 58 -1 1
0 47 -1 1
0 49 -1 1
0 50 -1 1
0 59 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
10
end_operator
begin_operator
push o6 dir2
1
62 1
13
0 48 -1 1
0 58 -1 1
0 47 -1 1
0 49 -1 1
0 50 -1 1
0 59 -1 1
0 60 -1 1
0 61 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
1
end_operator
begin_operator
push o6 dir3
0
14
0 48 -1 1
0 58 -1 1
0 47 -1 1
0 49 -1 1
0 50 -1 1
0 59 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
1
end_operator
begin_operator
push o6 dir4
0
14
0 48 -1 1
0 58 -1 1
0 47 -1 1
0 49 -1 1
0 50 -1 1
0 59 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
4
end_operator
begin_operator
push o7 dir1
1
43 1
11
0 53 -1 1
0 45 -1 1
0 46 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
16
end_operator
begin_operator
push o7 dir2
0
11
0 53 -1 1
0 45 -1 1
0 46 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
138
end_operator
begin_operator
push o7 dir3
0
11
0 53 -1 1
0 45 -1 1
0 46 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
1
end_operator
begin_operator
push o7 dir4
1
42 1
11
0 53 -1 1
0 45 -1 1
0 46 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
106
end_operator
begin_operator
push o8 dir1
0
12
0 54 -1 1
0 55 -1 1
0 56 -1 1
0 57 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
1
end_operator
begin_operator
push o8 dir2
0
12
0 54 -1 1
0 55 -1 1
0 56 -1 1
0 57 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
1
end_operator
begin_operator
push o8 dir3
2
63 1
29 1
11
0 54 -1 1
0 55 -1 1
0 56 -1 1
0 57 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
1
end_operator
begin_operator
push o8 dir4
2
64 1
30 1
11
0 54 -1 1
0 55 -1 1
0 56 -1 1
0 57 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
32
end_operator
begin_operator
push o9 dir1
0
13
0 48 -1 1
0 58 -1 1
0 49 -1 1
0 50 -1 1
0 59 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
1
end_operator
begin_operator
push o9 dir2
0
13
0 48 -1 1
0 58 -1 1
0 49 -1 1
0 50 -1 1
0 59 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
1
end_operator
begin_operator
push o9 dir3
1
33 1
13
0 48 -1 1
0 58 -1 1
0 49 -1 1
0 50 -1 1
0 59 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
1
end_operator
begin_operator
push o9 dir4
1
34 1
13
0 48 -1 1
0 58 -1 1
0 49 -1 1
0 50 -1 1
0 59 -1 1
0 60 -1 1
0 61 -1 1
0 62 -1 1
0 63 -1 1
0 64 -1 1
0 65 -1 1
0 66 -1 1
0 67 -1 1
2
end_operator
30
begin_rule
1
14 0
6 1 0
end_rule
begin_rule
1
15 0
7 1 0
end_rule
begin_rule
1
48 0
22 1 0
end_rule
begin_rule
1
54 0
28 1 0
end_rule
begin_rule
1
58 0
23 1 0
end_rule
begin_rule
1
55 0
29 1 0
end_rule
begin_rule
1
56 0
30 1 0
end_rule
begin_rule
1
25 0
12 1 0
end_rule
begin_rule
1
26 0
9 1 0
end_rule
begin_rule
1
16 0
8 1 0
end_rule
begin_rule
1
17 0
10 1 0
end_rule
begin_rule
1
51 0
20 1 0
end_rule
begin_rule
1
41 0
21 1 0
end_rule
begin_rule
1
52 0
19 1 0
end_rule
begin_rule
1
53 0
42 1 0
end_rule
begin_rule
1
45 0
43 1 0
end_rule
begin_rule
1
27 0
11 1 0
end_rule
begin_rule
1
18 0
13 1 0
end_rule
begin_rule
1
47 0
24 1 0
end_rule
begin_rule
1
49 0
33 1 0
end_rule
begin_rule
1
50 0
34 1 0
end_rule
begin_rule
1
46 0
44 1 0
end_rule
begin_rule
1
57 0
31 1 0
end_rule
begin_rule
1
59 0
32 1 0
end_rule
begin_rule
1
37 0
38 1 0
end_rule
begin_rule
1
37 0
39 1 0
end_rule
begin_rule
1
37 0
40 1 0
end_rule
begin_rule
1
35 0
38 1 0
end_rule
begin_rule
1
35 0
39 1 0
end_rule
begin_rule
1
35 0
36 1 0
end_rule
