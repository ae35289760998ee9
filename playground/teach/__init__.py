"""Teaching: the guided tour's chapters and the talk's figures."""
