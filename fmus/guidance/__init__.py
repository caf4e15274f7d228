"""HvGuidance: closed-loop entry guidance (variables :mod:`fmus.guidance.variables`, slave
:mod:`fmus.guidance.hv_guidance_slave`; readme ``fmus/guidance/README.md``)."""
