// planner module
