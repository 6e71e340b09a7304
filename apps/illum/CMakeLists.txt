# placeholder: the illum command is being written
