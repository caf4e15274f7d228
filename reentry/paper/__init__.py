"""The paper, figure by figure: ``python -m reentry.paper`` flies every case of the paper's
Section IV (:mod:`reentry.paper.cases`), judges its claims from the flights
(:mod:`reentry.paper.claims`, with :mod:`reentry.paper.measures`), draws Figs. 2-13
(:mod:`reentry.paper.figures`) and writes the report (:mod:`reentry.paper.report`)."""
