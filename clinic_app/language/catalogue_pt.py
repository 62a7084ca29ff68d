"""European Portuguese for the window's texts, keyed by the English source (gui.i18n.tr).

A text with `{fields}` keeps the same fields; pt-PT spelling (Acordo Ortográfico de 1990),
«» quotes, decimal commas in numbers written here. A test (tests/gui/test_portuguese.py)
checks that every text the GUI passes to `tr` (or marks with `N_`) is here.
"""

from __future__ import annotations

PT: dict[str, str] = {
    # --- the main window, menus, shortcuts, standard buttons, errors ------------------------
    "Clinic app": "Aplicação clínica",
    "Clinic app — motion assessment": "Aplicação clínica — avaliação do movimento",
    "Database: {url}": "Base de dados: {url}",
    "&File": "&Ficheiro",
    "Settings…": "Definições…",
    "Quit": "Sair",
    "&Help": "&Ajuda",
    "Guide": "Guia",
    "Keyboard shortcuts": "Atalhos de teclado",
    "Settings saved.": "Definições guardadas.",
    "Settings": "Definições",
    "Patients": "Pacientes",
    "Children and therapists, heights, notes": "Crianças e terapeutas, alturas, notas",
    "Sessions": "Sessões",
    "A child's sessions and their recordings": "As sessões de uma criança e as suas gravações",
    "Processing": "Processamento",
    "Recordings being reconstructed in 3D": "Gravações a ser reconstruídas em 3D",
    "Review": "Revisão",
    "Video with skeletons, and the 3D view": "Vídeo com os esqueletos e a vista 3D",
    "Calibration": "Calibração",
    "Fit the focal model; camera intrinsics": "Ajustar o modelo focal; parâmetros intrínsecos da câmara",
    "Patients, Sessions, Processing, Review, Calibration":
        "Pacientes, Sessões, Processamento, Revisão, Calibração",
    "New patient": "Novo paciente",
    "Search patients": "Procurar pacientes",
    "Import a recording": "Importar uma gravação",
    "Process the selected recording": "Processar a gravação selecionada",
    "Review the selected recording": "Rever a gravação selecionada",
    "Export the child's report": "Exportar o relatório da criança",
    "Space": "Espaço",
    "Play / pause (Review)": "Reproduzir / pausar (Revisão)",
    "Left / Right": "Esquerda / Direita",
    "Previous / next frame (Review)": "Imagem anterior / seguinte (Revisão)",
    "Undo the last role correction (Review)": "Anular a última correção de papel (Revisão)",
    "Cancel processing": "Cancelar o processamento",
    "The guide": "O guia",
    "OK": "OK",
    "Cancel": "Cancelar",
    "Save": "Guardar",
    "Close": "Fechar",
    "Yes": "Sim",
    "No": "Não",
    "Something unexpected went wrong. Nothing half-written was kept. The details were written to the log file {log}; please send it to your support contact.":
        "Ocorreu um erro inesperado. Nada ficou gravado a meio. Os pormenores foram escritos no "
        "ficheiro de registo {log}; envie-o ao seu contacto de apoio.",
    "(no log file)": "(sem ficheiro de registo)",
    # --- the guide --------------------------------------------------------------------------
    "Clinic app — a short guide": "Aplicação clínica — um guia breve",
    "First steps": "Primeiros passos",
    "Who is who": "Quem é quem",
    "Reports and videos": "Relatórios e vídeos",
    "Patients: press “New patient…” and give the child a pseudonymous code (never a name) and, if you know it, the birth month. Add the child's height with “Add height…”; register the therapist the same way. Whatever you do applies to the person highlighted in the list.":
        "Pacientes: prima «Novo paciente…» e dê à criança um código pseudónimo (nunca um nome) "
        "e, se o souber, o mês de nascimento. Acrescente a altura da criança com «Acrescentar "
        "altura…»; registe o terapeuta da mesma forma. Tudo o que fizer aplica-se à pessoa "
        "destacada na lista.",
    "Sessions: choose the child, press “New session…”, then import the session's video (“Import…” or drop the file on the list). Nothing is stored before you confirm the preview.":
        "Sessões: escolha a criança, prima «Nova sessão…» e importe o vídeo da sessão "
        "(«Importar…» ou largue o ficheiro na lista). Nada é guardado antes de confirmar a "
        "pré-visualização.",
    "Processing: “Process” finds everyone in every frame and places them in 3D. It runs in the background; cancel it at any time and “Resume interrupted” continues where it stopped. Double-click a finished recording to review it.":
        "Processamento: «Processar» encontra todas as pessoas em cada imagem e coloca-as em 3D. "
        "Corre em segundo plano; cancele quando quiser e «Retomar interrompidos» continua onde "
        "parou. Faça duplo clique numa gravação terminada para a rever.",
    "After processing, the application suggests who the child and the therapist are (the therapist's suit colour, body size, who is registered). In Review, click a skeleton to say who it is — the child, the therapist, someone else or not a person — or press “Who is who…” to go through everyone with a picture of each (faces pixelated). Each answer places the people again with their own heights; Ctrl+Z undoes the last one.":
        "Depois do processamento, a aplicação sugere quem são a criança e o terapeuta (a cor do "
        "fato do terapeuta, o tamanho do corpo, quem está registado). Na Revisão, clique num "
        "esqueleto para dizer quem é — a criança, o terapeuta, outra pessoa ou algo que não é "
        "uma pessoa — ou prima «Quem é quem…» para ver todos, cada um com uma imagem (rostos "
        "pixelizados). Cada resposta volta a colocar as pessoas com as suas próprias alturas; "
        "Ctrl+Z anula a última.",
    "Distances are only as good as the camera model. Without calibration the application assumes a typical camera and says how uncertain distances are. On the Calibration page, film people of known height standing at measured distances and follow the three steps written on the page; the fitted model is then used for that camera.":
        "As distâncias valem o que vale o modelo da câmara. Sem calibração, a aplicação assume "
        "uma câmara típica e diz qual a incerteza das distâncias. Na página Calibração, filme "
        "pessoas de altura conhecida, de pé, a distâncias medidas, e siga os três passos "
        "escritos na página; o modelo ajustado passa a ser usado para essa câmara.",
    "Patients > “Export report…” writes a PDF of the child's measures across sessions for the clinical meeting.":
        "Pacientes > «Exportar relatório…» escreve um PDF com as medidas da criança ao longo "
        "das sessões, para a reunião clínica.",
    "Review > “Export video…” writes an mp4 with the skeletons, roles and time drawn (faces pixelated while “Hide faces” is on) that plays in a browser and in PowerPoint; “Save picture…” saves the frame you see.":
        "Revisão > «Exportar vídeo…» escreve um mp4 com os esqueletos, os papéis e o tempo "
        "desenhados (rostos pixelizados enquanto «Ocultar rostos» estiver ligado) que se vê num "
        "navegador e no PowerPoint; «Guardar imagem…» guarda a imagem que está a ver.",
    # --- the patients page ------------------------------------------------------------------
    "{years} y {months} m": "{years} a {months} m",
    "child": "criança",
    "therapist": "terapeuta",
    "age unknown": "idade desconhecida",
    "before birth?": "antes do nascimento?",
    "Correct height": "Corrigir a altura",
    "Please confirm": "Confirme, por favor",
    "Writing the report for {code}…": "A escrever o relatório de {code}…",
    "Select a patient": "Selecione um paciente",
    "born {month}": "nascido(a) em {month}",
    "birth month not given": "mês de nascimento não indicado",
    "Restore": "Repor",
    "Archive": "Arquivar",
    "Delete the height {height} m of {day}? Sessions processed with it keep their results.":
        "Apagar a altura de {height} m de {day}? As sessões processadas com ela mantêm os seus "
        "resultados.",
    "Report written to {path}": "Relatório escrito em {path}",
    "Writing the report for {code}: {percent} {message}":
        "A escrever o relatório de {code}: {percent} {message}",
    "  — archived": "  — arquivado",
    "  (archived)": "  (arquivado)",
    "no activity noted": "sem atividade anotada",
    "Height over time": "Altura ao longo do tempo",
    "e.g. C017": "p. ex. C017",
    "A pseudonymous code, never the person's name": "Um código pseudónimo, nunca o nome da pessoa",
    "Child": "Criança",
    "Therapist": "Terapeuta",
    "YYYY-MM (optional)": "AAAA-MM (opcional)",
    "Code": "Código",
    "Role": "Papel",
    "Born (year-month)": "Nascimento (ano-mês)",
    "Sex": "Sexo",
    "Notes": "Notas",
    "Standing height in metres, e.g. 1.12": "Altura de pé em metros, p. ex. 1,12",
    "Measured in the clinic": "Medida na clínica",
    "Reported by a parent": "Indicada por um dos pais",
    "Date": "Data",
    "Height": "Altura",
    "Source": "Origem",
    "Height (m)": "Altura (m)",
    "Search by code or notes (Ctrl+F)": "Procurar por código ou notas (Ctrl+F)",
    "Everyone": "Todos",
    "Children": "Crianças",
    "Therapists": "Terapeutas",
    "Show archived": "Mostrar arquivados",
    "Children and therapists, by pseudonymous code": "Crianças e terapeutas, por código pseudónimo",
    "New patient…": "Novo paciente…",
    "Register a child or a therapist (Ctrl+N)": "Registar uma criança ou um terapeuta (Ctrl+N)",
    "Save notes": "Guardar notas",
    "Hide this person from the lists; nothing is deleted":
        "Ocultar esta pessoa das listas; nada é apagado",
    "Export report…": "Exportar relatório…",
    "A PDF of the child's motor-skill progress (Ctrl+E)":
        "Um PDF da evolução motora da criança (Ctrl+E)",
    "Add height…": "Acrescentar altura…",
    "Add height": "Acrescentar altura",
    "Correct…": "Corrigir…",
    "Delete": "Apagar",
    "Sessions with the child's age on that day": "Sessões, com a idade da criança nesse dia",
    "Height history": "Histórico de alturas",
    "No heights recorded yet": "Ainda sem alturas registadas",
    "(not given)": "(não indicado)",
    "Female": "Feminino",
    "Male": "Masculino",
    "Other": "Outro",
    "Sessions (age on the day)": "Sessões (idade no dia)",
    "Settings saved. The new language is used from the next start.":
        "Definições guardadas. A nova língua é usada a partir do próximo arranque.",
    # --- the processing page ----------------------------------------------------------------
    "{done} / {total} frames": "{done} / {total} imagens",
    " — suggested: {people}; confirm them in Review (Who is who…)":
        " — sugestão: {people}; confirme na Revisão (Quem é quem…)",
    "{fps} frames/s": "{fps} imagens/s",
    "{clock} left": "faltam {clock}",
    "recording {id}": "gravação {id}",
    "Processing {recording}": "A processar {recording}",
    "starting the model…": "a iniciar o modelo…",
    "done": "concluído",
    " — no child or therapist recognised: say who is who in Review":
        " — nenhuma criança ou terapeuta reconhecido: indique quem é quem na Revisão",
    "processing failed": "o processamento falhou",
    "stopped part-way; Resume continues where it stopped":
        "parado a meio; Retomar continua onde parou",
    "No interrupted processing to resume.": "Não há processamento interrompido a retomar.",
    "Starting the next recording…": "A iniciar a gravação seguinte…",
    "next recording…": "gravação seguinte…",
    "Nothing is being processed.": "Nada está a ser processado.",
    "%p %": "%p %",
    "processed": "processada",
    "processed at {fps} frames per second": "processada a {fps} imagens por segundo",
    "{role} (person {track}": "{role} (pessoa {track}",
    "waiting": "em espera",
    "Double-click to review it.": "Duplo clique para a rever.",
    "Stop after the current frame; what is done is kept and processing resumes from there next time (Esc)":
        "Parar depois da imagem atual; o que está feito é mantido e o processamento retoma daí "
        "na próxima vez (Esc)",
    "Resume interrupted": "Retomar interrompidos",
    "Queue every recording whose processing was cancelled or cut short by closing the application":
        "Pôr em fila todas as gravações cujo processamento foi cancelado ou interrompido ao "
        "fechar a aplicação",
    "Recordings waiting, processed one after another":
        "Gravações em espera, processadas uma após outra",
    "Remove from queue": "Retirar da fila",
    "Now": "Agora",
    "Waiting": "Em espera",
    "Finished": "Terminados",
    # --- the report dialog ------------------------------------------------------------------
    "US Letter": "Carta (EUA)",
    "Export the report of {child}": "Exportar o relatório de {child}",
    "Choose…": "Escolher…",
    "All sessions": "Todas as sessões",
    "Notes printed on the report's cover": "Notas impressas na capa do relatório",
    "Open the PDF when it is written": "Abrir o PDF quando estiver escrito",
    "Replace the file if it exists": "Substituir o ficheiro se já existir",
    "Save as": "Guardar como",
    "Language": "Língua",
    "Paper": "Papel",
    "Period": "Período",
    "Notes (this report only)": "Notas (só deste relatório)",
    "Export": "Exportar",
    "Export report": "Exportar relatório",
    "PDF (*.pdf)": "PDF (*.pdf)",
    "{child}_report.pdf": "{child}_relatorio.pdf",
    "from": "de",
    "to": "a",
    "Choose where to save the report.": "Escolha onde guardar o relatório.",
    "The period ends ({end}) before it starts ({start}); correct one of the dates.":
        "O período termina ({end}) antes de começar ({start}); corrija uma das datas.",
    "The folder {folder} does not exist; choose where to save the report.":
        "A pasta {folder} não existe; escolha onde guardar o relatório.",
    "{path} exists: choose another name, or tick “Replace the file if it exists”.":
        "{path} já existe: escolha outro nome ou marque «Substituir o ficheiro se já existir».",
    # --- the sessions page ------------------------------------------------------------------
    "Videos (*.mp4 *.avi *.mov *.mkv *.m4v);;All files (*)":
        "Vídeos (*.mp4 *.avi *.mov *.mkv *.m4v);;Todos os ficheiros (*)",
    "Videos (*.mp4 *.avi *.mov *.mkv);;All files (*)":
        "Vídeos (*.mp4 *.avi *.mov *.mkv);;Todos os ficheiros (*)",
    "Select or create a session first; a recording belongs to a session.":
        "Selecione ou crie primeiro uma sessão; uma gravação pertence a uma sessão.",
    "no recording": "sem gravação",
    "not processed yet": "ainda não processada",
    "{done} of {total} processed": "{done} de {total} processadas",
    "(none)": "(nenhum)",
    "Import recording": "Importar gravação",
    "{width}×{height} px, {fps} fps, {frames} frames ({seconds} s)":
        "{width}×{height} px, {fps} fps, {frames} imagens ({seconds} s)",
    "Choose a child first; sessions belong to a child.":
        "Escolha primeiro uma criança; as sessões pertencem a uma criança.",
    "not calibrated": "não calibrada",
    "Select a recording to set its camera.": "Selecione uma gravação para indicar a sua câmara.",
    "No camera is known yet; add one in Settings or with `clinic-app cameras add`.":
        "Ainda não há câmaras conhecidas; acrescente uma nas Definições ou com "
        "`clinic-app cameras add`.",
    "Select a recording to process.": "Selecione uma gravação para processar.",
    "Select a recording to review.": "Selecione uma gravação para rever.",
    "New session": "Nova sessão",
    "e.g. imitation game with the robot": "p. ex. jogo de imitação com o robô",
    "Activity": "Atividade",
    "(no preview)": "(sem pré-visualização)",
    "The camera that filmed it (its focal model and intrinsics are used)":
        "A câmara que a filmou (são usados o seu modelo focal e os seus parâmetros intrínsecos)",
    "File": "Ficheiro",
    "Video": "Vídeo",
    "Import": "Importar",
    "Camera of the recording": "Câmara da gravação",
    "A known camera (add cameras with their calibration in Settings or with `clinic-app cameras add`)":
        "Uma câmara conhecida (acrescente câmaras com a sua calibração nas Definições ou com "
        "`clinic-app cameras add`)",
    "The recording's finished run is placed again with this camera, from the stored keypoints: the pose model does not run again, and the old run is kept.":
        "O processamento terminado da gravação é colocado de novo com esta câmara, a partir dos "
        "pontos guardados: o modelo de pose não volta a correr e o processamento antigo é "
        "mantido.",
    "Set camera": "Indicar câmara",
    "Set camera…": "Indicar câmara…",
    "Drop video files here to import them into the selected session":
        "Largue aqui ficheiros de vídeo para os importar para a sessão selecionada",
    "The child whose sessions are shown": "A criança cujas sessões são mostradas",
    "New session…": "Nova sessão…",
    "Import recording…": "Importar gravação…",
    "Add a video of this session (Ctrl+I), or drop files on the list":
        "Acrescentar um vídeo desta sessão (Ctrl+I), ou largar ficheiros na lista",
    "Process": "Processar",
    "Reconstruct both people in 3D; runs in the background (Ctrl+P)":
        "Reconstruir as duas pessoas em 3D; corre em segundo plano (Ctrl+P)",
    "Watch the recording with the skeletons drawn over it (Ctrl+R)":
        "Ver a gravação com os esqueletos desenhados por cima (Ctrl+R)",
    "Attach or replace the camera that filmed the recording; its run is placed again without running the model":
        "Associar ou substituir a câmara que filmou a gravação; o processamento é colocado de "
        "novo sem voltar a correr o modelo",
    "Recordings of the selected session": "Gravações da sessão selecionada",
    "Length": "Duração",
    "fps": "fps",
    "Size": "Tamanho",
    "waiting to be processed": "à espera de ser processada",
    "interrupted (resume it on the Processing page)":
        "interrompida (retome-a na página Processamento)",
    "stopped part-way (resume continues where it stopped)":
        "parada a meio (retomar continua onde parou)",
    "recording {recording} of session {session}": "gravação {recording} da sessão {session}",
    "recording {recording} of session {session}, run {run}":
        "gravação {recording} da sessão {session}, processamento {run}",
    "The recording file {path} is missing; it may have been moved or deleted.":
        "O ficheiro da gravação {path} não existe; pode ter sido movido ou apagado.",
    "{file} cannot be opened as a video.": "{file} não pode ser aberto como vídeo.",
    "Frame {frame} of {file} cannot be read.": "A imagem {frame} de {file} não pode ser lida.",
    "Report export is not available yet in this version of clinic_app; the child's data is kept and can be exported once it is.":
        "A exportação de relatórios ainda não está disponível nesta versão da aplicação; os "
        "dados da criança são mantidos e poderão ser exportados quando estiver.",
    "Processing is not available yet in this version of clinic_app; the recording is stored and can be processed once it is.":
        "O processamento ainda não está disponível nesta versão da aplicação; a gravação fica "
        "guardada e poderá ser processada quando estiver.",
    # --- the review page --------------------------------------------------------------------
    "{recording}  ·  {n} people tracked": "{recording}  ·  {n} pessoas seguidas",
    "frame {frame} of {total}": "imagem {frame} de {total}",
    "Pause": "Pausa",
    "Play": "Reproduzir",
    "Open a clinic database first; recordings are reviewed from it.":
        "Abra primeiro uma base de dados da clínica; as gravações são revistas a partir dela.",
    "Save picture": "Guardar imagem",
    "PNG (*.png)": "PNG (*.png)",
    "The recording {path} has not been processed yet; process it on the Processing page first.":
        "A gravação {path} ainda não foi processada; processe-a primeiro na página "
        "Processamento.",
    "Open a processed recording first; the picture is of its video frame.":
        "Abra primeiro uma gravação processada; a imagem é do seu vídeo.",
    "The picture could not be written to {path}; choose a folder you can write to.":
        "Não foi possível escrever a imagem em {path}; escolha uma pasta onde possa escrever.",
    ", shown run {run}": ", processamento mostrado {run}",
    "Cancel export": "Cancelar a exportação",
    "Writing the video…": "A escrever o vídeo…",
    "Export video…": "Exportar vídeo…",
    "Export video": "Exportar vídeo",
    "MP4 video (*.mp4)": "Vídeo MP4 (*.mp4)",
    "Writing the video: {percent} ({message})": "A escrever o vídeo: {percent} ({message})",
    "Writing the video: {percent}": "A escrever o vídeo: {percent}",
    "faces pixelated": "rostos pixelizados",
    "faces shown": "rostos visíveis",
    "Video written ({start}–{end}, {faces}) to {path}":
        "Vídeo escrito ({start}–{end}, {faces}) em {path}",
    "Video export cancelled; no file was written.":
        "Exportação do vídeo cancelada; nenhum ficheiro foi escrito.",
    "Open a processed recording first; the video is of it.":
        "Abra primeiro uma gravação processada; o vídeo é dela.",
    "This is the child": "Esta é a criança",
    "This is the therapist": "Este é o terapeuta",
    "Someone else (a parent, another adult)": "Outra pessoa (um dos pais, outro adulto)",
    "Not a person (a robot, a chair, a poster)": "Não é uma pessoa (um robô, uma cadeira, um cartaz)",
    "Undo: person {track} as {role}": "Anular: pessoa {track} como {role}",
    "Store who this person is for the whole recording":
        "Guardar quem é esta pessoa para toda a gravação",
    "Who is who for everyone…": "Quem é quem, para todos…",
    "Undo (nothing to undo)": "Anular (nada a anular)",
    "back to the suggested role": "de volta ao papel sugerido",
    "Person {track}: {said}. Placing everyone again with their roles' heights…":
        "Pessoa {track}: {said}. A colocar todos de novo com as alturas dos seus papéis…",
    "Everyone was placed again with their roles' heights; the review shows the corrected placement. Undo: Ctrl+Z.":
        "Todos foram colocados de novo com as alturas dos seus papéis; a revisão mostra a "
        "colocação corrigida. Anular: Ctrl+Z.",
    "Open a processed recording from the Sessions page.":
        "Abra uma gravação processada a partir da página Sessões.",
    "◀ Frame": "◀ Imagem",
    "Frame ▶": "Imagem ▶",
    "Previous frame (Left arrow)": "Imagem anterior (seta para a esquerda)",
    "Play or pause (Space)": "Reproduzir ou pausar (Espaço)",
    "Next frame (Right arrow)": "Imagem seguinte (seta para a direita)",
    "Drag to move through the recording": "Arraste para percorrer a gravação",
    "Playback speed: a quarter, half, real time or twice real time":
        "Velocidade de reprodução: um quarto, metade, tempo real ou o dobro do tempo real",
    "Hide faces": "Ocultar rostos",
    "Pixelate every face in the picture, in saved pictures and in exported videos":
        "Pixelizar todos os rostos na imagem, nas imagens guardadas e nos vídeos exportados",
    "Tip: click a skeleton on the video to say who it is — the child, the therapist, someone else, or not a person. “Who is who…” goes through everyone at once. Grey skeletons are not decided yet; a correction places everyone again with their role's height and can be undone (Ctrl+Z).":
        "Dica: clique num esqueleto no vídeo para dizer quem é — a criança, o terapeuta, outra "
        "pessoa, ou algo que não é uma pessoa. «Quem é quem…» percorre todos de uma vez. Os "
        "esqueletos cinzentos ainda não estão decididos; uma correção volta a colocar todos com "
        "a altura do seu papel e pode ser anulada (Ctrl+Z).",
    "Got it": "Percebi",
    "Smoothed": "Suavizado",
    "Show the temporally smoothed skeletons instead of the raw ones":
        "Mostrar os esqueletos suavizados no tempo em vez dos originais",
    "Who is who…": "Quem é quem…",
    "Confirm who each tracked person is: child, therapist, other or not a person":
        "Confirmar quem é cada pessoa seguida: criança, terapeuta, outra ou não é uma pessoa",
    "An mp4 of this recording with the skeletons, roles and time drawn, to show in a meeting (faces pixelated while “Hide faces” is on)":
        "Um mp4 desta gravação com os esqueletos, os papéis e o tempo desenhados, para mostrar "
        "numa reunião (rostos pixelizados enquanto «Ocultar rostos» estiver ligado)",
    "Save picture…": "Guardar imagem…",
    "Save the video frame with its skeletons as a PNG picture (faces pixelated while “Hide faces” is on)":
        "Guardar a imagem do vídeo com os seus esqueletos como PNG (rostos pixelizados enquanto "
        "«Ocultar rostos» estiver ligado)",
    "3D (drag to turn, wheel to zoom; the grid is the floor, 1 m squares)":
        "3D (arraste para rodar, roda do rato para aproximar; a grelha é o chão, quadrados de "
        "1 m)",
    "Seen from above: the camera at the bottom, distance upwards. Green: the therapy zone, 1.9–2.5 m from the camera, where the child and therapist are meant to play.":
        "Visto de cima: a câmara em baixo, a distância para cima. Verde: a zona de terapia, a "
        "1,9–2,5 m da câmara, onde a criança e o terapeuta devem brincar.",
    "Speed": "Velocidade",
    "{role} (person {track})": "{role} (pessoa {track})",
    "therapy zone": "zona de terapia",
    "Drag to turn the view, use the wheel to zoom, double-click to reset.":
        "Arraste para rodar a vista, use a roda do rato para aproximar, duplo clique para repor.",
    "Seen from above: the camera is at the bottom, distance grows upwards.":
        "Visto de cima: a câmara está em baixo, a distância cresce para cima.",
    "No one reconstructed in this frame": "Ninguém reconstruído nesta imagem",
    "Therapy zone (1.9–2.5 m)": "Zona de terapia (1,9–2,5 m)",
    "Camera": "Câmara",
    "Floor grid (1 m)": "Grelha do chão (1 m)",
    "right": "direita",
    "up": "cima",
    "depth": "profundidade",
    "Someone else": "Outra pessoa",
    "Not a person": "Não é uma pessoa",
    "Not decided": "Por decidir",
    "Click a skeleton to say who it is: the child, the therapist, someone else, or not a person.":
        "Clique num esqueleto para dizer quem é: a criança, o terapeuta, outra pessoa, ou algo "
        "que não é uma pessoa.",
    "Orange: only the child; blue: only the therapist; green: both; grey: someone whose role is not decided yet; empty: no one reconstructed. Click to go to that moment.":
        "Laranja: só a criança; azul: só o terapeuta; verde: ambos; cinzento: alguém cujo papel "
        "ainda não está decidido; vazio: ninguém reconstruído. Clique para ir a esse momento.",
    "Loading the picture…": "A carregar a imagem…",
    "No recording open": "Nenhuma gravação aberta",
    # --- who is who -------------------------------------------------------------------------
    ", confidence {percent}": ", confiança {percent}",
    "\nConfirmed as {role}.": "\nConfirmado como {role}.",
    "Person {track}: seen in {frames} frames.\nSuggested: {role} (cue {cue}{conf})":
        "Pessoa {track}: vista em {frames} imagens.\nSugestão: {role} (indício: {cue}{conf})",
    "Choose a role for at least one person first.":
        "Escolha primeiro um papel para pelo menos uma pessoa.",
    "Say who each tracked person is. The suggestion of the cues is selected; faces are pixelated. Confirming places everyone again with their role's height.":
        "Diga quem é cada pessoa seguida. A sugestão dos indícios está selecionada; os rostos "
        "estão pixelizados. Confirmar volta a colocar todos com a altura do seu papel.",
    "Confirm roles": "Confirmar papéis",
    "no picture": "sem imagem",
    # --- words of the core ------------------------------------------------------------------
    "female": "feminino",
    "male": "masculino",
    "other": "outro",
    "measured": "medida",
    "reported": "indicada",
    "manual": "manual",
    "suit": "fato",
    "geometry": "geometria",
    "stature": "estatura",
    "registered": "registo",
    "only-person": "única pessoa",
    "short": "breve",
    "unknown": "desconhecido",
    "checkerboard": "tabuleiro de xadrez",
    "people": "pessoas",
    "bundled multi-person BlazePose (LiteRT, CPU)":
        "BlazePose multipessoa incluído (LiteRT, CPU)",
    "CRMH (Jiang et al. 2020) in torch: the authors' checkpoint and a user-supplied SMPL model":
        "CRMH (Jiang et al. 2020) em torch: o ponto de controlo dos autores e um modelo SMPL "
        "fornecido pelo utilizador",
    "no cue decided": "nenhum indício decidiu",
    "set by the user": "indicado pelo utilizador",
    " Distances about ±{percent} of each distance (±{metres} m at {depth} m).":
        " Distâncias com cerca de ±{percent} de cada distância (±{metres} m a {depth} m).",
    "Camera calibrated with people at known distances.":
        "Câmara calibrada com pessoas a distâncias conhecidas.",
    "Camera calibrated: its measured intrinsics give the focal length.":
        "Câmara calibrada: os seus parâmetros intrínsecos medidos dão a distância focal.",
    "Warning: camera not calibrated; its focal length was estimated from the people's recorded heights.":
        "Aviso: câmara não calibrada; a sua distância focal foi estimada a partir das alturas "
        "registadas das pessoas.",
    "Warning: the clinic's general focal model was used; distances may be off by an unknown amount.":
        "Aviso: foi usado o modelo focal geral da clínica; as distâncias podem ter um erro "
        "desconhecido.",
    "Warning: camera not calibrated; a typical camera of its kind was assumed. Calibrate it on the Calibration page.":
        "Aviso: câmara não calibrada; foi assumida uma câmara típica do seu tipo. Calibre-a na "
        "página Calibração.",
    # --- settings ---------------------------------------------------------------------------
    "red": "vermelho",
    "orange": "laranja",
    "yellow": "amarelo",
    "green": "verde",
    "turquoise": "turquesa",
    "blue": "azul",
    "purple": "roxo",
    "pink": "cor-de-rosa",
    "dark to bright shades": "tons escuros a claros",
    ", pale ones too": ", também os pálidos",
    "dark shades": "tons escuros",
    "bright shades": "tons claros",
    "Hue, saturation, value (OpenCV ranges) from {low} to {high}":
        "Matiz, saturação, valor (escalas do OpenCV) de {low} a {high}",
    "Database file": "Ficheiro da base de dados",
    "SQLite database (*.sqlite *.db)": "Base de dados SQLite (*.sqlite *.db)",
    "Folder with the model files": "Pasta com os ficheiros do modelo",
    "A recording showing the therapist": "Uma gravação que mostre o terapeuta",
    "Suit colour: {colour}": "Cor do fato: {colour}",
    "{backend} (not available)": "{backend} (não disponível)",
    "Frame {frame} of {path} cannot be shown.": "A imagem {frame} de {path} não pode ser mostrada.",
    "CRMH-p: focal length from each person's height (recommended)":
        "CRMH-p: distância focal a partir da altura de cada pessoa (recomendado)",
    "CRMH: one focal length for everyone": "CRMH: uma só distância focal para todos",
    "Known camera: scale each body to its recorded height":
        "Câmara conhecida: escalar cada corpo para a sua altura registada",
    "Known camera: fit each person's own skeleton to the 2D joints (most accurate)":
        "Câmara conhecida: ajustar o esqueleto de cada pessoa às articulações 2D (o mais exato)",
    "default: the clinic database in your user data folder":
        "predefinição: a base de dados da clínica na sua pasta de dados de utilizador",
    "A SQLite file path or a database URL (for a shared clinic server)":
        "O caminho de um ficheiro SQLite ou o URL de uma base de dados (para um servidor "
        "partilhado da clínica)",
    "Browse…": "Procurar…",
    "default: the bundled pose model": "predefinição: o modelo de pose incluído",
    "The pose model that finds people in each frame":
        "O modelo de pose que encontra as pessoas em cada imagem",
    "The language of the window's words, numbers and dates":
        "A língua das palavras, números e datas da janela",
    "The camera used when a recording does not name one":
        "A câmara usada quando uma gravação não indica nenhuma",
    "full resolution": "resolução completa",
    "Shrink frames to this longer side before processing (faster)":
        "Reduzir as imagens a este lado maior antes de processar (mais rápido)",
    " people": " pessoas",
    "At most this many people are followed in a recording (more people, slower processing); 10 covers a group of ten":
        "No máximo, este número de pessoas é seguido numa gravação (mais pessoas, processamento "
        "mais lento); 10 cobre um grupo de dez",
    "Pick from a frame…": "Escolher numa imagem…",
    "Click on the therapist's suit in a frame of a recording":
        "Clique no fato do terapeuta numa imagem de uma gravação",
    "Default blue": "Azul predefinido",
    "Database": "Base de dados",
    "Model files": "Ficheiros do modelo",
    "Pose backend": "Modelo de pose",
    "Placement": "Colocação",
    "Processing size": "Tamanho de processamento",
    "People followed": "Pessoas seguidas",
    "Therapist's suit": "Fato do terapeuta",
    "Click on the therapist's suit": "Clique no fato do terapeuta",
    "Click on the suit (not on a shadow).": "Clique no fato (não numa sombra).",
    "A new database location is used after the application restarts.":
        "Uma nova localização da base de dados é usada depois de reiniciar a aplicação.",
    # --- calibration ------------------------------------------------------------------------
    "(type the height)": "(escreva a altura)",
    "A video with people at known distances": "Um vídeo com pessoas a distâncias conhecidas",
    "Finding people…": "A procurar pessoas…",
    "Sample added: f = {focal} px for {height} m at {depth} m.":
        "Amostra acrescentada: f = {focal} px para {height} m a {depth} m.",
    "f(height) = {slope} × height + {intercept} px   ·   R² = {r2}   ·   {inliers} of {samples} samples are inliers   (paper: {paper_slope} × height + {paper_intercept}, R² {paper_r2})":
        "f(altura) = {slope} × altura + {intercept} px   ·   R² = {r2}   ·   {inliers} de "
        "{samples} amostras concordantes   (artigo: {paper_slope} × altura + {paper_intercept}, "
        "R² {paper_r2})",
    "Checkerboard photos": "Fotografias do tabuleiro de xadrez",
    "Images (*.png *.jpg *.jpeg *.bmp *.tif)": "Imagens (*.png *.jpg *.jpeg *.bmp *.tif)",
    "Calibrated from {n} photos; reprojection error {rms} px.":
        "Calibrada a partir de {n} fotografias; erro de reprojeção {rms} px.",
    "Camera “{name}” saved with its intrinsics.":
        "Câmara «{name}» guardada com os seus parâmetros intrínsecos.",
    "{file} (session {session})": "{file} (sessão {session})",
    "person {n}: box {width}×{height} px": "pessoa {n}: caixa de {width}×{height} px",
    "{n} people found in frame {frame}.": "{n} pessoas encontradas na imagem {frame}.",
    "No one was found in this frame; try another frame.":
        "Não foi encontrada ninguém nesta imagem; experimente outra imagem.",
    "Find the people in a frame first, then choose one of them.":
        "Procure primeiro as pessoas numa imagem e depois escolha uma delas.",
    "\nSaved as “{name}” and active.": "\nGuardado como «{name}» e ativo.",
    "Choose a recording first.": "Escolha primeiro uma gravação.",
    "Fit the focal model before saving it.": "Ajuste o modelo focal antes de o guardar.",
    "residual (px)": "resíduo (px)",
    "height (m)": "altura (m)",
    "A recording in which people stand at distances you measured":
        "Uma gravação em que as pessoas estão de pé a distâncias que mediu",
    "Other file…": "Outro ficheiro…",
    "A frame where the person stands still at the measured distance":
        "Uma imagem em que a pessoa está parada à distância medida",
    "Find people in this frame": "Procurar pessoas nesta imagem",
    "The people found; choose one below": "As pessoas encontradas; escolha uma abaixo",
    "Who this is; their recorded height is filled in":
        "Quem é; a sua altura registada é preenchida",
    " m": " m",
    " mm": " mm",
    " px": " px",
    "Distance from the camera to the person, measured on the floor":
        "Distância da câmara à pessoa, medida no chão",
    "Add sample": "Acrescentar amostra",
    "Remove sample": "Retirar amostra",
    "Person in the frame": "Pessoa na imagem",
    "Who is it": "Quem é",
    "Distance to camera": "Distância à câmara",
    "1 · Samples at known distances": "1 · Amostras a distâncias conhecidas",
    "Weighted by depth (paper)": "Ponderado pela profundidade (artigo)",
    "Plain least squares": "Mínimos quadrados simples",
    "Fit focal model": "Ajustar o modelo focal",
    "Add samples of at least two people of different heights, then fit.":
        "Acrescente amostras de pelo menos duas pessoas de alturas diferentes e depois ajuste.",
    "e.g. Kinect room A, 2026-12": "p. ex. Kinect sala A, 2026-12",
    "Save and make active": "Guardar e ativar",
    "Name": "Nome",
    "2 · Fit": "2 · Ajuste",
    "Add checkerboard photos…": "Acrescentar fotografias do tabuleiro…",
    "Calibrate from photos": "Calibrar a partir das fotografias",
    "Save intrinsics for this camera": "Guardar os parâmetros intrínsecos desta câmara",
    "By hand (the camera's factory values)": "À mão (os valores de fábrica da câmara)",
    "Camera name": "Nome da câmara",
    "Focal length across (fx)": "Distância focal na horizontal (fx)",
    "Focal length down (fy)": "Distância focal na vertical (fy)",
    "Picture centre across (cx)": "Centro da imagem na horizontal (cx)",
    "Picture centre down (cy)": "Centro da imagem na vertical (cy)",
    "Image width": "Largura da imagem",
    "Image height": "Altura da imagem",
    "From a printed checkerboard": "A partir de um tabuleiro de xadrez impresso",
    "Inner corners across": "Cantos interiores na horizontal",
    "Inner corners down": "Cantos interiores na vertical",
    "Square size": "Tamanho do quadrado",
    "3 · Camera intrinsics": "3 · Parâmetros intrínsecos da câmara",
    "Who": "Quem",
    "Distance (m)": "Distância (m)",
    "Apparent size (focal px)": "Tamanho aparente (px focais)",
    "Frame": "Imagem",
    "Recording": "Gravação",
    "The focal length this sample implies, in pixels: how large the person looks for their height and distance (the paper's f = d · h_px / H)":
        "A distância focal que esta amostra implica, em píxeis: o tamanho com que a pessoa "
        "aparece para a sua altura e distância (f = d · h_px / H do artigo)",
    "Teach the application how big people of known height look at known distances from this camera. 1. Film people standing still at distances you measured on the floor (for example 1.5, 2.5 and 3.5 m), at least two people of different heights. 2. Choose that recording and a frame where one of them stands at a measured distance, then press “Find people in this frame”. 3. Choose the person (numbered as in the picture), who it is, and the distance; press “Add sample”. Repeat for every person and distance, then go to step 2.":
        "Ensine à aplicação o tamanho com que pessoas de altura conhecida aparecem a distâncias "
        "conhecidas desta câmara. 1. Filme pessoas paradas, de pé, a distâncias que mediu no "
        "chão (por exemplo 1,5, 2,5 e 3,5 m), pelo menos duas pessoas de alturas diferentes. "
        "2. Escolha essa gravação e uma imagem em que uma delas esteja a uma distância medida e "
        "prima «Procurar pessoas nesta imagem». 3. Escolha a pessoa (numerada como na imagem), "
        "quem é, e a distância; prima «Acrescentar amostra». Repita para cada pessoa e "
        "distância e passe ao passo 2.",
    "Press “Fit focal model”: the application finds how the apparent size depends on a person's height. Points far from the line (hollow red) are left out; if many are, check their distances and heights in step 1. Then give the model a name, choose the camera and press “Save and make active”: recordings of this camera are placed with it from then on.":
        "Prima «Ajustar o modelo focal»: a aplicação descobre como o tamanho aparente depende "
        "da altura de uma pessoa. Os pontos longe da reta (vermelhos, vazios) ficam de fora; se "
        "forem muitos, verifique as suas distâncias e alturas no passo 1. Depois dê um nome ao "
        "modelo, escolha a câmara e prima «Guardar e ativar»: a partir daí, as gravações desta "
        "câmara são colocadas com ele.",
    "Only if you know the camera's lens values, or can photograph a printed checkerboard: either type the values from the camera's documentation, or print a checkerboard, photograph it 10-20 times from different angles with this camera, add the photos and press “Calibrate from photos”. Then save them for the camera.":
        "Só se conhecer os valores da objetiva da câmara ou puder fotografar um tabuleiro de "
        "xadrez impresso: escreva os valores da documentação da câmara, ou imprima um "
        "tabuleiro, fotografe-o 10-20 vezes de ângulos diferentes com esta câmara, acrescente "
        "as fotografias e prima «Calibrar a partir das fotografias». Depois guarde-os para a "
        "câmara.",
    "the model folder's {file}": "o {file} da pasta do modelo",
    "Folder's": "O da pasta",
    "Read this file from the model folder again": "Voltar a ler este ficheiro da pasta do modelo",
    "{backend} model files": "Ficheiros do modelo {backend}",
    "not needed: the files found beside it stand for it":
        "não é preciso: os ficheiros encontrados ao lado fazem as suas vezes",
    " (obtain it from {where})": " (onde o obter: {where})",
    "Processing failed: {reason}": "O processamento falhou: {reason}",
    "Processing failed (as recorded, in English): {reason}":
        "O processamento falhou (tal como registado, em inglês): {reason}",
    "The file to use as {file}": "O ficheiro a usar como {file}",
    "All files (*)": "Todos os ficheiros (*)",
    "found": "encontrado",
    "missing": "em falta",
    "wrong shape": "forma errada",
    "wrong checksum": "soma de verificação errada",
    " (`clinic-app models check` says where to obtain it)":
        " (`clinic-app models check` diz onde o obter)",
}
