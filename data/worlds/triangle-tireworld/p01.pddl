; A triangle of 3 locations on a side (6 in all). Written by data/worlds/ppddl_problems.py.
(define (problem triangle-tireworld-p01)
  (:domain triangle-tireworld)
  (:objects
    l-1-1 l-1-2 l-1-3 l-2-1 l-2-2 l-3-1 - location)
  (:init
    (vehicle-at l-1-1) (road l-1-1 l-1-2) (road l-1-1 l-2-1) (road l-1-2 l-1-3)
    (road l-1-2 l-2-2) (road l-2-1 l-3-1) (road l-2-1 l-1-2) (road l-2-2 l-1-3)
    (road l-3-1 l-2-2) (spare-in l-2-1) (spare-in l-2-2) (spare-in l-3-1))
  (:goal (vehicle-at l-1-3))
  (:goal-reward 1)
  (:metric maximize (reward)))
