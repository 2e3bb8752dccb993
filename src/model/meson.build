model_src += files('model_params.c', 'model_friction.c', 'model_law_paper.c', 'model_law_polach.c', 'model_law_table.c', 'model_eom.c',
                   'model_drive.c', 'model_network.c', 'model_drive_paper.c',
                   'model_system.c')
