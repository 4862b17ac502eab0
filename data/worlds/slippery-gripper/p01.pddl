; 3 blocks on the table. Written by data/worlds/ppddl_problems.py.
(define (problem slippery-gripper-p01)
  (:domain slippery-gripper)
  (:objects b1 b2 b3 - block)
  (:init
    (on b2 table) (on b1 table) (on b3 table))
  (:goal (and (on b2 b1) (painted b2)))
  (:goal-reward 1)
  (:metric maximize (reward)))
