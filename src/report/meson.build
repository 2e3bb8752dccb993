report_src += files('report_document.c', 'report_claims.c', 'report_results.c', 'report_onset.c', 'report_paperdata.c', 'report_drive.c')
