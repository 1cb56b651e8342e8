// trajectory module
