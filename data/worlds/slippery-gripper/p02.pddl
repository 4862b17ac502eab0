; 4 blocks on the table. Written by data/worlds/ppddl_problems.py.
(define (problem slippery-gripper-p02)
  (:domain slippery-gripper)
  (:objects b1 b2 b3 b4 - block)
  (:init
    (on b4 table) (on b2 b4) (on b3 b2) (on b1 b3))
  (:goal (and (on b3 b2) (painted b3)))
  (:goal-reward 1)
  (:metric maximize (reward)))
