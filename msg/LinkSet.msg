# The robots a plan counts on at one step: the ids j with C_j(k) = 1 (DESIGN.md 4.14-4.16).
int32[] robot_ids
