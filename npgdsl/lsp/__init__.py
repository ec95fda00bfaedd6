"""The language server of npgdsl (``npgc lsp``).

:mod:`npgdsl.lsp.index` answers an editor's questions about circuit sources
(pure, language side only); :mod:`npgdsl.lsp.server` speaks the Language
Server Protocol over stdio with pygls. Nothing here is imported by the
compiler.
"""
