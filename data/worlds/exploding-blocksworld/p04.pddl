; 6 blocks. Written by data/worlds/ppddl_problems.py.
(define (problem exploding-blocksworld-p04)
  (:domain exploding-blocksworld)
  (:objects b1 b2 b3 b4 b5 b6 - block)
  (:init
    (hand-empty) (on-table b3) (on b6 b3) (on b5 b6) (on b2 b5) (on b1 b2) (on b4 b1)
    (clear b4))
  (:goal (and (on b1 b4) (on b2 b1)))
  (:goal-reward 1)
  (:metric maximize (reward)))
