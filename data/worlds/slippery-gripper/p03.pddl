; 6 blocks on the table. Written by data/worlds/ppddl_problems.py.
(define (problem slippery-gripper-p03)
  (:domain slippery-gripper)
  (:objects b1 b2 b3 b4 b5 b6 - block)
  (:init
    (on b6 table) (on b3 b6) (on b4 b3) (on b2 b4) (on b5 b2) (on b1 b5))
  (:goal (and (on b4 b6) (painted b4)))
  (:goal-reward 1)
  (:metric maximize (reward)))
