# The documentation holds together: citations of doc/*.md sections in the
# source, relative links and tables in README.md and doc/, the README's length.
test('docs', find_program('python3'), args : [files('test_docs.py')],
     suite : 'docs', env : test_env, timeout : 60)
