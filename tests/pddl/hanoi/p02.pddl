; Three discs, the largest already on peg3: d1 and d2 follow it (three
; moves).  The full three-disc tower (seven moves) is beyond cpop's POP
; search within the tests' time limit.
(define (problem hanoi-3-half)
  (:domain hanoi)
  (:objects peg1 peg2 peg3 d1 d2 d3)
  (:init (disc d1) (disc d2) (disc d3)
         (smaller d1 peg1) (smaller d1 peg2) (smaller d1 peg3)
         (smaller d2 peg1) (smaller d2 peg2) (smaller d2 peg3)
         (smaller d3 peg1) (smaller d3 peg2) (smaller d3 peg3)
         (smaller d1 d2) (smaller d1 d3) (smaller d2 d3)
         (clear peg2) (clear d3) (clear d1)
         (on d3 peg3) (on d2 peg1) (on d1 d2))
  (:goal (and (on d3 peg3) (on d2 d3) (on d1 d2))))
