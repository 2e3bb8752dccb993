model_src += files('common.c', 'params.c', 'friction.c', 'law_paper.c', 'eom.c')
