; 5 blocks. Written by data/worlds/ppddl_problems.py.
(define (problem exploding-blocksworld-p03)
  (:domain exploding-blocksworld)
  (:objects b1 b2 b3 b4 b5 - block)
  (:init
    (hand-empty) (on-table b5) (on b2 b5) (on b1 b2) (clear b1) (on-table b3) (clear b3)
    (on-table b4) (clear b4))
  (:goal (and (on b3 b5) (on b2 b3) (on b1 b2) (on b4 b1)))
  (:goal-reward 1)
  (:metric maximize (reward)))
